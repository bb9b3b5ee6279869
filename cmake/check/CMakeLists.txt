# make check-install's CMake project: a user's program (tests/install_check.c,
# EVOREG_CHECK_SOURCE) built against an installed evoreg's CMake package,
# found through CMAKE_PREFIX_PATH, once for each imported target of both
# builds, shared and static. make check-install runs the programs and reads
# what each links (readelf). -Devoreg_USE_STATIC_LIBS=ON: evoreg::evoreg
# and evoreg::evoreg-q16 must be the static libraries; EVOREG_CHECK_VERSION:
# the version asked for (0.1: a later one must fail).
cmake_minimum_required(VERSION 3.10)
project(evoreg_install_check C)

set(EVOREG_CHECK_VERSION 0.1 CACHE STRING "the evoreg version find_package asks for")
find_package(evoreg ${EVOREG_CHECK_VERSION} REQUIRED COMPONENTS float fixed)

# The package's paths come from where it was found, not where it was built.
get_target_property(_location evoreg::evoreg-static IMPORTED_LOCATION)
get_filename_component(_found_prefix "${evoreg_DIR}/../../.." ABSOLUTE)
string(FIND "${_location}" "${_found_prefix}/lib/" _at)
if(NOT _at EQUAL 0)
    message(FATAL_ERROR "evoreg::evoreg-static is ${_location}, outside ${_found_prefix}")
endif()

foreach(_build evoreg evoreg-q16)
    get_target_property(_chosen evoreg::${_build} INTERFACE_LINK_LIBRARIES)
    if(evoreg_USE_STATIC_LIBS)
        set(_expected evoreg::${_build}-static)
    else()
        set(_expected evoreg::${_build}-shared)
    endif()
    if(NOT _chosen STREQUAL _expected)
        message(FATAL_ERROR "evoreg::${_build} links ${_chosen}, not ${_expected}")
    endif()
    foreach(_target ${_build} ${_build}-shared ${_build}-static)
        add_executable(check-${_target} "${EVOREG_CHECK_SOURCE}")
        target_link_libraries(check-${_target} PRIVATE evoreg::${_target})
        # install_check.c sizes a static buffer by the header's macros
        # where it links statically, as a firmware would.
        if(_target MATCHES "-static$")
            target_compile_definitions(check-${_target} PRIVATE EVOREG_STATIC_LINKING_ONLY)
        endif()
    endforeach()
endforeach()
