# Debian splits OpenCV into per-module -dev packages; only the meta package libopencv-dev (which
# pulls in VTK, Qt and ~1 GB more) ships OpenCVConfig.cmake. We need two modules, so we install
# just those packages and define the imported targets here: opencv::core, ::imgproc, and
# OpenCV_LIBS listing them. Not imgcodecs: it links GDAL and a dozen codecs, ~70 ms at every
# process start (images are read by io/image_io.h with libpng/libjpeg); not calib3d: the
# homography of rectify is imgproc's getPerspectiveTransform.
find_path(FENESTRA_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
set(OpenCV_INCLUDE_DIRS ${FENESTRA_OPENCV_INCLUDE_DIR})
# cvconfig.h lives in the multiarch include directory on Debian.
find_path(FENESTRA_OPENCV_ARCH_INCLUDE_DIR opencv2/cvconfig.h
  PATHS /usr/include/${CMAKE_LIBRARY_ARCHITECTURE}/opencv4 NO_DEFAULT_PATH)
if(FENESTRA_OPENCV_ARCH_INCLUDE_DIR)
  list(APPEND OpenCV_INCLUDE_DIRS ${FENESTRA_OPENCV_ARCH_INCLUDE_DIR})
endif()
set(OpenCV_LIBS)
foreach(module core imgproc)
  find_library(FENESTRA_OPENCV_${module}_LIBRARY NAMES opencv_${module} REQUIRED)
  add_library(opencv::${module} SHARED IMPORTED)
  set_target_properties(opencv::${module} PROPERTIES
    IMPORTED_LOCATION ${FENESTRA_OPENCV_${module}_LIBRARY}
    INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${OpenCV_INCLUDE_DIRS}"
    INTERFACE_INCLUDE_DIRECTORIES "${OpenCV_INCLUDE_DIRS}")
  list(APPEND OpenCV_LIBS opencv::${module})
endforeach()
message(STATUS "OpenCV modules: ${OpenCV_LIBS} (${FENESTRA_OPENCV_INCLUDE_DIR})")
