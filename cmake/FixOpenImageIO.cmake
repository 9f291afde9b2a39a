# Debian 12's OpenImageIO config lists /usr/include/opencv4 (which exists only with
# libopencv-dev) and /usr/include (which, as an -isystem directory, breaks libstdc++'s
# #include_next) among its include directories. Keep only the existing, non-system ones.
foreach(target OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
  if(TARGET ${target})
    foreach(prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
      get_target_property(dirs ${target} ${prop})
      if(dirs)
        set(kept)
        foreach(d IN LISTS dirs)
          if(EXISTS "${d}" AND NOT d STREQUAL "/usr/include")
            list(APPEND kept "${d}")
          endif()
        endforeach()
        set_target_properties(${target} PROPERTIES ${prop} "${kept}")
      endif()
    endforeach()
  endif()
endforeach()
