# Debian 12's OpenImageIO 2.4 config lists /usr/include/opencv4 in its interface include
# directories though libopencv-dev is not needed (nor installed); CMake refuses a missing path,
# so drop any listed directory that does not exist.
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
if(_oiio_inc)
  set(_oiio_keep)
  foreach(_d ${_oiio_inc})
    if(EXISTS "${_d}")
      list(APPEND _oiio_keep "${_d}")
    endif()
  endforeach()
  set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_keep}")
endif()

ps1x_module(image ps1x_common OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util fmt::fmt
  nlohmann_json::nlohmann_json glm::glm)
