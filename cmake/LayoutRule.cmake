# The layering rule, checked at configure time: a library's files may include only Eigen, the
# standard library and the libraries named, so simulation never leaks into what the services
# run and no DDS, file or logging header slips into the numerics.
function(monorail_enforce_includes directory)
  set(allowed ${ARGN})
  list(JOIN allowed "|" allowed_alternatives)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS "${directory}/include/*.hpp" "${directory}/src/*.cpp")
  foreach(source IN LISTS sources)
    file(STRINGS "${source}" includes REGEX "^[ \t]*#[ \t]*include")
    foreach(line IN LISTS includes)
      if(NOT line MATCHES "#[ \t]*include[ \t]*(<Eigen/[A-Za-z]+>|<[a-z_]+>|\"monorail/(${allowed_alternatives})/[a-z_]+\\.hpp\")")
        message(FATAL_ERROR "${directory}/ may include only Eigen, the standard library and "
                            "monorail/{${allowed_alternatives}}: ${source}: ${line}")
      endif()
    endforeach()
  endforeach()
endfunction()

# What the services run stays free of the laboratory: no file under these folders may include
# the simulation's or the experiments' headers, or the adapters of the simulation's files.
function(monorail_keep_out_of_the_laboratory)
  foreach(directory IN LISTS ARGN)
    file(GLOB_RECURSE sources CONFIGURE_DEPENDS "${directory}/*.hpp" "${directory}/*.cpp")
    list(FILTER sources EXCLUDE REGEX "/simulation/")
    foreach(source IN LISTS sources)
      file(STRINGS "${source}" includes
           REGEX "^[ \t]*#[ \t]*include[ \t]*\"monorail/(simulation|experiments|adapters/simulation)/")
      if(includes)
        message(FATAL_ERROR "${source} is part of what the services run and may not include "
                            "the laboratory: ${includes}")
      endif()
    endforeach()
  endforeach()
endfunction()
