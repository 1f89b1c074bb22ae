# One consumer per exported target, built against an installed hexplorer the way a user's
# project is: find_package with the parts as components, each executable linking its one
# target.  CONSUME lists the targets to build, separated by commas (default: every
# installed part and the umbrella hexplorer::hexplorer).
cmake_minimum_required(VERSION 3.25)
project(hexplorer_consumers LANGUAGES CXX)
string(REPLACE "," ";" CONSUME "${CONSUME}")
find_package(hexplorer CONFIG REQUIRED COMPONENTS hexplorer ${CONSUME})
if(NOT CONSUME)
  set(CONSUME hexplorer ${hexplorer_PARTS})
endif()
# A robot model comes only from the description loader: the consumers of the parts that
# need a whole one (sim, bullet, render) link hexplorer::description as well.
set(needs_model sim bullet render)
foreach(part IN LISTS CONSUME)
  add_executable(consume_${part} ${part}.cpp)
  target_link_libraries(consume_${part} PRIVATE hexplorer::${part})
  if(part IN_LIST needs_model)
    target_link_libraries(consume_${part} PRIVATE hexplorer::description)
  endif()
endforeach()
