// can_send_error_frame IFACE CLASSES [B0 .. B7]: writes one SocketCAN error frame
// (CAN_ERR_FLAG | CLASSES, hex; payload bytes hex) to IFACE through a raw socket, as a
// controller's driver would report it — for the tests' bus-off and error-passive runs
// on vcan, which has no controller of its own.
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

int main(int argc, char** argv) {
  if (argc < 3 || argc > 11) {
    std::fprintf(stderr, "usage: can_send_error_frame IFACE CLASSES_HEX [BYTE_HEX ...8]\n");
    return 2;
  }
  can_frame cf{};
  cf.can_id = CAN_ERR_FLAG | (static_cast<canid_t>(std::strtoul(argv[2], nullptr, 16)) & CAN_ERR_MASK);
  cf.len = CAN_ERR_DLC;
  for (int i = 3; i < argc; ++i) cf.data[i - 3] = static_cast<__u8>(std::strtoul(argv[i], nullptr, 16));
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    std::fprintf(stderr, "can_send_error_frame: socket: %s\n", std::strerror(errno));
    return 1;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex(argv[1]));
  if (addr.can_ifindex == 0 || ::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 ||
      ::write(fd, &cf, sizeof cf) != static_cast<ssize_t>(sizeof cf)) {
    std::fprintf(stderr, "can_send_error_frame: %s: %s\n", argv[1], std::strerror(errno));
    return 1;
  }
  ::close(fd);
  return 0;
}
