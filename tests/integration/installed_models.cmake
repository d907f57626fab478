# An installed layout finds its models (issue 5): <prefix>/bin/eyecontact with the robot config in
# <prefix>/etc/eyecontact and the BlazeFace model in <prefix>/share/eyecontact/models, run from
# another working directory without EYECONTACT_MODEL_DIR. The model gets a name that exists only
# in that prefix, so the source-tree fallback cannot be what finds it.
#   cmake -DEYECONTACT=<bin> -DSOURCE_DIR=<src> -DWORK=<scratch dir> -P installed_models.cmake
set(prefix ${WORK}/prefix)
file(REMOVE_RECURSE ${prefix})
file(MAKE_DIRECTORY ${prefix}/bin ${prefix}/etc/eyecontact ${prefix}/share/eyecontact/models/blazeface)
file(COPY ${EYECONTACT} DESTINATION ${prefix}/bin)
get_filename_component(exe_name ${EYECONTACT} NAME)
set(model ${SOURCE_DIR}/models/blazeface/face_detection_front_128x128_barracuda.onnx)
if(NOT EXISTS ${model})
  message(FATAL_ERROR "${model} is missing: run tools/fetch-models")
endif()
file(COPY_FILE ${model} ${prefix}/share/eyecontact/models/blazeface/installed-only.onnx)
file(READ ${SOURCE_DIR}/config/eyecontact.yaml yaml)
string(REPLACE "blazeface: models/blazeface/face_detection_front_128x128_barracuda.onnx"
               "blazeface: models/blazeface/installed-only.onnx" yaml "${yaml}")
if(NOT yaml MATCHES "installed-only.onnx")
  message(FATAL_ERROR "config/eyecontact.yaml no longer names the BlazeFace model as expected")
endif()
file(WRITE ${prefix}/etc/eyecontact/eyecontact.yaml "${yaml}")
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env --unset=EYECONTACT_MODEL_DIR
          ${prefix}/bin/${exe_name} head --json --config ${prefix}/etc/eyecontact/eyecontact.yaml
          /usr/share/matplotlib/mpl-data/sample_data/grace_hopper.jpg
  WORKING_DIRECTORY ${WORK}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(REMOVE_RECURSE ${prefix})
if(NOT rc EQUAL 0 OR NOT out MATCHES "\"quality\":\"fine\"")
  message(FATAL_ERROR "the installed eyecontact did not find its model (exit ${rc}):\n${out}\n${err}")
endif()
message(STATUS "installed layout: model found in <prefix>/share/eyecontact/models")
