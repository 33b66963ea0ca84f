# Warnings for host C++ targets. nvcc targets set their own.
function(gridsph_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wno-unknown-pragmas>)
endfunction()
