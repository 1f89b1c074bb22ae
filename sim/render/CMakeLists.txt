# hexplorer::render — the OSMesa off-screen renderer of the walking robot, and the H.264/MP4
# encoder and PNG writer of its frames.  OSMesa, FFmpeg and Cairo stay PRIVATE.
# Do NOT link libGL (OpenGL::GL): libOSMesa exports the gl* entry points itself, and with
# glvnd's libGL first on the link line every GL call goes nowhere (black frames).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil)
pkg_check_modules(RENDER_CAIRO REQUIRED IMPORTED_TARGET cairo)
hexplorer_add_part(render SOURCES renderer.cpp scene.cpp overlay.cpp video_encoder.cpp png_writer.cpp)
target_link_libraries(hexplorer_render
  PUBLIC hexplorer::hexplorer hexplorer::sim
  PRIVATE hexplorer::cli PkgConfig::OSMESA PkgConfig::FFMPEG PkgConfig::RENDER_CAIRO)
hexplorer_part_dependencies(render PRIVATE "hexplorer_find_pkg(OSMESA osmesa)"
  "hexplorer_find_pkg(FFMPEG libavcodec libavformat libavutil)" "hexplorer_find_pkg(RENDER_CAIRO cairo)")
