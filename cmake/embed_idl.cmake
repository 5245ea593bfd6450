# Writes OUTPUT: a C++ source defining maglev::runtime::embedded_idl_files(), the text of every
# IDL file given in FILES (so recordings can store the schemas of the build that made them).
set(body "")
foreach(file ${FILES})
  get_filename_component(name ${file} NAME)
  file(READ ${file} text)
  string(APPEND body "      {\"${name}\", R\"maglevidl(${text})maglevidl\"},\n")
endforeach()
file(WRITE ${OUTPUT}.tmp "// Generated from idl/*.idl by cmake/embed_idl.cmake. Do not edit.
#include \"maglev/runtime/embedded_idl.hpp\"

namespace maglev::runtime {

const std::map<std::string, std::string, std::less<>>& embedded_idl_files() {
  static const std::map<std::string, std::string, std::less<>> files = {
${body}  };
  return files;
}

}  // namespace maglev::runtime
")
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different ${OUTPUT}.tmp ${OUTPUT})
