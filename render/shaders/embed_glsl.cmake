# cmake -DSRC=<file.glsl> -DOUT=<file.cpp> -DSYMBOL=<name> -P embed_glsl.cmake
# Writes a C++ source that defines tviv::render::shaders::<SYMBOL> as the file's text (declared in
# the generated tviv_render_shaders.hpp). Run at build time by render/CMakeLists.txt, again
# whenever the .glsl (or this script) changes.
file(READ "${SRC}" text)
set(delimiter "tviv_glsl")
string(FIND "${text}" ")${delimiter}\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${SRC}: contains the raw-string delimiter )${delimiter}\"")
endif()
get_filename_component(name "${SRC}" NAME)
set(code "// Generated from render/shaders/${name} by render/shaders/embed_glsl.cmake: edit the .glsl.\n")
string(APPEND code "#include \"tviv_render_shaders.hpp\"\n\n")
string(APPEND code "namespace tviv::render::shaders {\n")
string(APPEND code "extern const char ${SYMBOL}[] = R\"${delimiter}(${text})${delimiter}\";\n")
string(APPEND code "}  // namespace tviv::render::shaders\n")
file(WRITE "${OUT}" "${code}")
