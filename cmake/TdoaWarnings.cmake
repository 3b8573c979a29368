# Compiler warnings for our own targets only (link tdoa_warnings privately; it is not exported).
add_library(tdoa_warnings INTERFACE)
target_compile_options(tdoa_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                 -Wcast-align -Woverloaded-virtual
                                 -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough>
  # GCC 12 reports std::string concatenation at -O3 as overlapping memcpy (GCC bug 105329).
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>
  $<$<AND:$<BOOL:${TDOA_WERROR}>,$<CXX_COMPILER_ID:GNU,Clang>>:-Werror>)

if(TDOA_SANITIZE)
  # Applied to everything built in this tree, so that tests and library agree on the runtime.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
