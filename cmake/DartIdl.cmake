# dart_idl_library(NAME MODULE_DIR dir IDLS files... DEPS targets...): compiles IDL files with
# fastddsgen (2.x, GEN_API_VER 1, matching Fast DDS 2.9) at build time into
# ${CMAKE_BINARY_DIR}/idl_gen/<module>/ and builds them as the library dart::idl_<name>.
# Generated code lives only in the build tree. One fastddsgen run per library (the JVM start is
# the slow part); every output depends on every IDL of the library, so an edited #include
# target regenerates its includers too. DEPS names other IDL libraries whose files are
# #included (their generated headers are found through their include directories).
find_program(FASTDDSGEN fastddsgen REQUIRED)
find_program(DART_CPP cpp REQUIRED)  # fastddsgen runs the C preprocessor

function(dart_idl_library name)
  cmake_parse_arguments(ARG "" "MODULE_DIR" "IDLS;DEPS" ${ARGN})
  set(out_root ${CMAKE_BINARY_DIR}/idl_gen)
  set(out_dir ${out_root}/${ARG_MODULE_DIR})
  file(MAKE_DIRECTORY ${out_dir})
  set(sources)
  set(headers)
  set(idl_paths)
  foreach(idl ${ARG_IDLS})
    get_filename_component(base ${idl} NAME_WE)
    list(APPEND idl_paths ${CMAKE_CURRENT_SOURCE_DIR}/${idl})
    list(APPEND sources ${out_dir}/${base}.cxx ${out_dir}/${base}PubSubTypes.cxx)
    list(APPEND headers ${out_dir}/${base}.h ${out_dir}/${base}PubSubTypes.h)
  endforeach()
  set(log ${out_dir}/fastddsgen.log)
  # fastddsgen exits 0 on some errors, so its log is printed when a file is missing afterwards.
  # Its preprocessed IDL goes to a temporary folder of this build (-t): in the default one (/tmp,
  # same file names) two builds on one machine read each other's files.
  set(tmp_dir ${out_dir}/.fastddsgen_tmp)
  add_custom_command(
    OUTPUT ${sources} ${headers}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir} ${tmp_dir}
    COMMAND sh -c [=[gen=$0 pp=$1 out=$2 inc=$3 tmp=$4; shift 4; "$gen" -replace -cs -ppPath "$pp" -t "$tmp" -d "$out" -I "$inc" "$@" > "$out/fastddsgen.log" 2>&1 || fail=1; for idl in "$@"; do test -f "$out/$(basename "$idl" .idl)PubSubTypes.cxx" || fail=1; done; if [ -n "$fail" ]; then cat "$out/fastddsgen.log"; exit 1; fi]=]
            ${FASTDDSGEN} ${DART_CPP} ${out_dir} ${CMAKE_CURRENT_SOURCE_DIR}/${ARG_MODULE_DIR}
            ${tmp_dir} ${idl_paths}
    COMMAND ${CMAKE_COMMAND} -E touch_nocreate ${sources} ${headers}
    DEPENDS ${idl_paths}
    COMMENT "fastddsgen ${ARG_MODULE_DIR}: ${ARG_IDLS}"
    VERBATIM)
  add_library(dart_idl_${name} ${sources} ${headers})
  add_library(dart::idl_${name} ALIAS dart_idl_${name})
  target_include_directories(dart_idl_${name} SYSTEM PUBLIC ${out_root} ${out_dir})
  target_link_libraries(dart_idl_${name} PUBLIC fastrtps fastcdr ${ARG_DEPS})
  set_target_properties(dart_idl_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
