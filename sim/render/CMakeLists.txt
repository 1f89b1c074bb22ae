# hexplorer::render — OSMesa off-screen renderer of the walking robot (sim/render/) and the
# H.264/MP4 encoder and PNG writer for its frames (sim/video/).
# Do NOT link libGL (OpenGL::GL): libOSMesa exports the gl* entry points itself, and with
# glvnd's libGL first on the link line every GL call goes nowhere (black frames).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil)
pkg_check_modules(RENDER_CAIRO REQUIRED IMPORTED_TARGET cairo)
hexplorer_add_library(render renderer.cpp ../video/video_encoder.cpp ../video/png_writer.cpp)
# Headers are included as "render/renderer.hpp", "video/video_encoder.hpp".
target_include_directories(hexplorer_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/hexplorer/sim>)
target_link_libraries(hexplorer_render
  PUBLIC hexplorer::hexplorer hexplorer::sim
  PRIVATE PkgConfig::OSMESA PkgConfig::FFMPEG PkgConfig::RENDER_CAIRO)
install(FILES image.hpp renderer.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hexplorer/sim/render)
install(FILES ../video/video_encoder.hpp ../video/png_writer.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hexplorer/sim/video)
