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

# What the services run stays free of the laboratory: no file under these folders (nor these
# files) may include the simulation's or the experiments' headers, or the adapters of the
# simulation's files, which live apart under adapters/.../simulation/.
function(monorail_keep_out_of_the_laboratory)
  set(sources "")
  foreach(place IN LISTS ARGN)
    if(IS_DIRECTORY "${place}")
      file(GLOB_RECURSE found CONFIGURE_DEPENDS "${place}/*.hpp" "${place}/*.cpp")
      list(APPEND sources ${found})
    else()
      list(APPEND sources "${place}")
    endif()
  endforeach()
  list(FILTER sources EXCLUDE REGEX
       "^${PROJECT_SOURCE_DIR}/adapters/(include/monorail/adapters|src)/simulation/")
  foreach(source IN LISTS sources)
    file(STRINGS "${source}" includes
         REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<]monorail/(simulation|experiments|adapters/simulation)/")
    if(includes)
      message(FATAL_ERROR "${source} is part of what the services run and may not include "
                          "the laboratory: ${includes}")
    endif()
  endforeach()
endfunction()

# The same rule on the link graph: none of these targets may reach a laboratory library.
function(monorail_link_out_of_the_laboratory)
  foreach(target IN LISTS ARGN)
    set(pending ${target})
    set(seen "")
    while(pending)
      list(POP_FRONT pending current)
      if(current IN_LIST seen OR NOT TARGET ${current})
        continue()
      endif()
      list(APPEND seen ${current})
      if(current MATCHES "^monorail_(simulation|simulation_files|experiments)$")
        message(FATAL_ERROR "${target} is part of what the services run and may not link "
                            "the laboratory: it reaches ${current}")
      endif()
      get_target_property(links ${current} LINK_LIBRARIES)
      get_target_property(interface_links ${current} INTERFACE_LINK_LIBRARIES)
      foreach(link IN LISTS links interface_links)
        string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" link "${link}")
        if(link AND NOT link MATCHES "NOTFOUND$")
          list(APPEND pending ${link})
        endif()
      endforeach()
    endwhile()
  endforeach()
endfunction()
