# An installed layout finds its models (issue 5): <prefix>/bin/eyecontact with the robot config in
# <prefix>/etc/eyecontact and the two BlazeFace models in <prefix>/share/eyecontact/models, run
# from another working directory without EYECONTACT_MODEL_DIR. The models get names that exist
# only in that prefix, so the source-tree fallback cannot be what finds them.
#   cmake -DEYECONTACT=<bin> -DSOURCE_DIR=<src> -DWORK=<scratch dir> -P installed_models.cmake
set(prefix ${WORK}/prefix)
file(REMOVE_RECURSE ${prefix})
file(MAKE_DIRECTORY ${prefix}/bin ${prefix}/etc/eyecontact ${prefix}/share/eyecontact/models/blazeface)
file(COPY ${EYECONTACT} DESTINATION ${prefix}/bin)
get_filename_component(exe_name ${EYECONTACT} NAME)
file(READ ${SOURCE_DIR}/config/eyecontact.yaml yaml)
foreach(pair "blazeface:front_128x128:installed-only" "blazeface_back:back_256x256:installed-only-back")
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 key)
  list(GET pair 1 kind)
  list(GET pair 2 name)
  set(model ${SOURCE_DIR}/models/blazeface/face_detection_${kind}_barracuda.onnx)
  if(NOT EXISTS ${model})
    message(FATAL_ERROR "${model} is missing: run tools/fetch-models")
  endif()
  file(COPY_FILE ${model} ${prefix}/share/eyecontact/models/blazeface/${name}.onnx)
  string(REPLACE " ${key}: models/blazeface/face_detection_${kind}_barracuda.onnx"
                 " ${key}: models/blazeface/${name}.onnx" yaml "${yaml}")
  if(NOT yaml MATCHES " ${key}: models/blazeface/${name}.onnx")
    message(FATAL_ERROR "config/eyecontact.yaml no longer names vision.models.${key} as expected")
  endif()
endforeach()
file(WRITE ${prefix}/etc/eyecontact/eyecontact.yaml "${yaml}")
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env --unset=EYECONTACT_MODEL_DIR
          ${prefix}/bin/${exe_name} head --json --config ${prefix}/etc/eyecontact/eyecontact.yaml
          /usr/share/matplotlib/mpl-data/sample_data/grace_hopper.jpg
  WORKING_DIRECTORY ${WORK}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(REMOVE_RECURSE ${prefix})
if(NOT rc EQUAL 0 OR NOT out MATCHES "\"quality\":\"fine\"")
  message(FATAL_ERROR "the installed eyecontact did not find its models (exit ${rc}):\n${out}\n${err}")
endif()
message(STATUS "installed layout: models found in <prefix>/share/eyecontact/models")
