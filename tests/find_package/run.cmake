# Installs adrcsm into a scratch prefix, then configures, builds and runs the consumer.
file(REMOVE_RECURSE ${WORK_DIR})
include(${CMAKE_CURRENT_LIST_DIR}/../support/steps.cmake)
step(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/core -DADRCSM_BUILD_TESTS=OFF
     -DADRCSM_BUILD_TOOLS=OFF -DADRCSM_BUILD_EXAMPLES=OFF -DADRCSM_BUILD_BENCH=OFF
     -DCMAKE_INSTALL_PREFIX=${WORK_DIR}/prefix)
step(${CMAKE_COMMAND} --build ${WORK_DIR}/core)
step(${CMAKE_COMMAND} --install ${WORK_DIR}/core)
step(${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR}/consumer
     -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
step(${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
step(${WORK_DIR}/consumer/consumer)
# A C-only project (no C++ enabled) links the C API.
step(${CMAKE_COMMAND} -S ${CONSUMER_DIR}/c_only -B ${WORK_DIR}/c_only
     -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
step(${CMAKE_COMMAND} --build ${WORK_DIR}/c_only)
step(${WORK_DIR}/c_only/c_consumer)
