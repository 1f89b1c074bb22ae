#!/usr/bin/env python3
"""Decode a candump capture of our own frames with Python cantools and can/hexplorer.dbc,
and compare every signal with what our C++ decoder read (the .expected file written by
can_capture beside the log).  Also re-encodes each frame with cantools and compares the
bytes, and checks that the DBC holds exactly the messages the capture covers.  With
--cycle-times (written by can_capture from include/hexplorer/can/protocol.hpp), also checks
that the cycle time cantools reads for every DBC message (GenMsgCycleTime) is the protocol's.

cantools is installed from PyPI into this test's own virtualenv (--venv).  If it cannot be
installed (PyPI unreachable), the test FAILS with a message saying so: it never skips.

usage: check_with_cantools.py --dbc can/hexplorer.dbc --log capture.log
                              --expected capture.expected [--cycle-times capture.cycles]
                              --venv DIR
"""
import argparse
import math
import os
import subprocess
import sys
import venv

CANTOOLS_REQUIREMENT = "cantools>=39,<47"


def fail(msg):
    print(f"FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def venv_python(venv_dir):
    return os.path.join(venv_dir, "bin", "python")


def ensure_cantools(venv_dir):
    """Create the virtualenv and install cantools into it (once); return its python."""
    py = venv_python(venv_dir)
    if not os.path.exists(py):
        try:
            venv.EnvBuilder(with_pip=True, clear=True).create(venv_dir)
        except Exception as e:  # noqa: BLE001 - any failure is fatal here
            fail(f"cannot create the virtualenv {venv_dir}: {e}")
    probe = subprocess.run([py, "-c", "import cantools"], capture_output=True)
    if probe.returncode != 0:
        print(f"installing {CANTOOLS_REQUIREMENT} from PyPI into {venv_dir} ...", flush=True)
        pip = subprocess.run([py, "-m", "pip", "install", "--quiet", CANTOOLS_REQUIREMENT],
                             capture_output=True, text=True)
        if pip.returncode != 0:
            fail("could not install cantools from PyPI (is PyPI reachable?); this test needs it "
                 f"and does not skip.\npip said:\n{pip.stdout}{pip.stderr}")
    return py


def na_value(sig):
    """Physical value of a signal's 'not available' raw code (see docs/can-protocol.md)."""
    raw = -(1 << (sig.length - 1)) if sig.is_signed else (1 << sig.length) - 1
    return raw * sig.scale + sig.offset


def close(a, b):
    return abs(a - b) <= 1e-9 * max(1.0, abs(a), abs(b))


def check(args):
    import cantools  # noqa: PLC0415 - only inside the virtualenv
    from cantools.logreader import Parser  # noqa: PLC0415

    print(f"cantools {cantools.__version__}")
    db = cantools.database.load_file(args.dbc, strict=True)
    expected = []
    with open(args.expected) as f:
        for lineno, line in enumerate(f, 1):
            parts = line.split()
            if len(parts) < 4:
                fail(f"{args.expected}:{lineno}: malformed line")
            values = {}
            for kv in parts[4:]:
                k, v = kv.split("=", 1)
                values[k] = float(v)
            expected.append((int(parts[0]), parts[1], parts[2], int(parts[3]), values))

    with open(args.log) as f:
        frames = [fr for fr in Parser(f) if fr is not None]
    if len(frames) != len(expected):
        fail(f"{args.log}: cantools read {len(frames)} frames, the capture has {len(expected)}")

    errors = []
    signals_checked = 0
    seen = set()
    for fr, (n, ts, name, dlc, want) in zip(frames, expected):
        where = f"{args.log}:{n}"
        try:
            msg = db.get_message_by_frame_id(fr.frame_id)
        except KeyError:
            errors.append(f"{where}: id 0x{fr.frame_id:03X} not in the DBC")
            continue
        seen.add(msg.name)
        if msg.name != name:
            errors.append(f"{where}: DBC names 0x{fr.frame_id:03X} {msg.name}, we {name}")
        if msg.is_extended_frame:
            errors.append(f"{where}: {msg.name} is an extended frame in the DBC")
        if len(fr.data) != dlc or msg.length != dlc:
            errors.append(f"{where}: length {len(fr.data)} (DBC {msg.length}, ours {dlc})")
        stamp = fr.timestamp.timestamp() if hasattr(fr.timestamp, "timestamp") else fr.timestamp
        if stamp is None or abs(float(stamp) - float(ts)) > 2e-6:
            errors.append(f"{where}: timestamp {fr.timestamp} != {ts}")
        got = db.decode_message(fr.frame_id, bytes(fr.data), decode_choices=False, scaling=True)
        if set(got) != set(want):
            errors.append(f"{where}: {msg.name} signals {sorted(got)} != ours {sorted(want)}")
            continue
        for sig in msg.signals:
            g, w = float(got[sig.name]), want[sig.name]
            signals_checked += 1
            if math.isnan(w):
                if not close(g, na_value(sig)):
                    errors.append(f"{where}: {msg.name}.{sig.name}: cantools {g!r}, ours n/a")
            elif not close(g, w):
                errors.append(f"{where}: {msg.name}.{sig.name}: cantools {g!r}, ours {w!r}")
        # cantools' encoder gives the same bytes from the decoded values
        again = db.encode_message(fr.frame_id, got, scaling=True, strict=False)
        if bytes(again) != bytes(fr.data):
            errors.append(f"{where}: cantools re-encodes {msg.name} as {bytes(again).hex()}, "
                          f"we sent {bytes(fr.data).hex()}")

    missing = sorted({m.name for m in db.messages} - seen)
    if missing and not args.allow_missing:
        errors.append(f"DBC messages absent from the capture: {missing}")
    cycles_checked = check_cycle_times(db, args.cycle_times, errors) if args.cycle_times else 0
    if errors:
        for e in errors[:50]:
            print(e, file=sys.stderr)
        fail(f"{len(errors)} mismatch(es) between cantools + {args.dbc} and our decoder")
    print(f"OK: {len(frames)} frames, {len(seen)} messages, {signals_checked} signals: "
          f"cantools + DBC agree with our decoder"
          + (f"; {cycles_checked} cycle times agree with the protocol" if args.cycle_times else ""))


def check_cycle_times(db, path, errors):
    """Every DBC message's cycle time as cantools reads it (GenMsgCycleTime; None or 0: not
    periodic) against the protocol's, one line "<name> <id> <ms>" per message in `path`."""
    want = {}
    with open(path) as f:
        for lineno, line in enumerate(f, 1):
            parts = line.split()
            if len(parts) != 3:
                fail(f"{path}:{lineno}: malformed line")
            want[parts[0]] = (int(parts[1]), int(parts[2]))
    if not want:
        fail(f"{path}: no messages")
    for msg in db.messages:
        if msg.name not in want:
            errors.append(f"{path}: the protocol has no message {msg.name} (DBC 0x{msg.frame_id:03X})")
            continue
        frame_id, ms = want.pop(msg.name)
        got = msg.cycle_time or 0
        if msg.frame_id != frame_id:
            errors.append(f"{msg.name}: DBC id 0x{msg.frame_id:03X}, protocol 0x{frame_id:03X}")
        if got != ms:
            errors.append(f"{msg.name}: DBC cycle time {msg.cycle_time!r} ms, protocol {ms} ms"
                          + (" (on event)" if ms == 0 else f" ({1000 / ms:g} Hz)"))
    for name, (frame_id, _) in sorted(want.items()):
        errors.append(f"{path}: protocol message {name} (0x{frame_id:03X}) is not in the DBC")
    return len(db.messages)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dbc", required=True)
    ap.add_argument("--log", required=True)
    ap.add_argument("--expected", required=True)
    ap.add_argument("--venv", required=True)
    ap.add_argument("--cycle-times", help="the protocol's cycle time of each message (can_capture)")
    ap.add_argument("--allow-missing", action="store_true",
                    help="a live capture: not every DBC message need appear in it")
    ap.add_argument("--inside", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.inside:
        check(args)
        return
    py = ensure_cantools(args.venv)
    r = subprocess.run([py, os.path.abspath(__file__), "--inside", "--dbc", args.dbc, "--log", args.log,
                        "--expected", args.expected, "--venv", args.venv]
                       + (["--allow-missing"] if args.allow_missing else [])
                       + (["--cycle-times", args.cycle_times] if args.cycle_times else []))
    sys.exit(r.returncode)


if __name__ == "__main__":
    main()
