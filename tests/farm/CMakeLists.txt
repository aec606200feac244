# Farm.SlurmArrayEqualsSingleRun: a private single-node Slurm cluster converts a sequence as a job
# array (scripts/slurm/s3d-array.sbatch); its outputs must equal a single run's byte for byte, also
# after a task is requeued mid-chunk. Exit 77 (skipped) where Slurm cannot run: not root, or the
# packages missing and not installable. Included by tests/CMakeLists.txt: add_subdirectory(farm).
if(TARGET s3d)
  add_test(NAME Farm.SlurmArrayEqualsSingleRun
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_array_test.sh $<TARGET_FILE:s3d>)
  set_tests_properties(Farm.SlurmArrayEqualsSingleRun PROPERTIES
                       SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS farm)
endif()
