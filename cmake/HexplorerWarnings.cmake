# Warnings are errors in our own code only (third-party headers come in as SYSTEM).
function(hexplorer_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
    -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast
    -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion
    -Wno-missing-field-initializers -Werror)
  # (designated initializers leave the rest of a style struct at its defaults on purpose)
endfunction()
