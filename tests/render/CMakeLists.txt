# The off-screen renderer, the H.264/MP4 encoder, the PNG writer and hexplorer-sim's
# --video/--snapshot (label: sim).  The videos are read back with libavformat/libavcodec.
pkg_check_modules(RENDER_TEST_FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil)
hexplorer_test(test_render_video SOURCES test_render_video.cpp
  LIBS hexplorer::render hexplorer::sim hexplorer::description PkgConfig::RENDER_TEST_FFMPEG LABELS sim)
if(TARGET hexplorer-sim)
  add_dependencies(test_render_video hexplorer-sim)
  target_compile_definitions(test_render_video PRIVATE HEXPLORER_SIM_APP="$<TARGET_FILE:hexplorer-sim>")
endif()
