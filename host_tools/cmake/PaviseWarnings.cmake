# Warnings are set per target, never globally.
function(pavise_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wshadow -Wconversion -Wno-sign-conversion)
  if(PAVISE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# The runtime's code-generation rules: no exceptions, no RTTI.
function(pavise_runtime_flags target)
  target_compile_options(${target} PRIVATE -fno-exceptions -fno-rtti)
endfunction()

function(pavise_sanitize target)
  if(PAVISE_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()
