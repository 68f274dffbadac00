# Host-only tests: they compare the runtime against KDL, FCL and OMPL, or drive the CLI.

# ---- robot: FK/IK against KDL (chain from the URDF via kdl_parser), generated constants up to date ---------------
find_package(orocos_kdl REQUIRED)
find_package(kdl_parser REQUIRED)
pavise_add_test(HOST NAME test_kinematics_kdl SOURCES test_kinematics_kdl.cpp
                LIBS pavise_host ${kdl_parser_LIBRARIES} ${orocos_kdl_LIBRARIES} LABELS host)
target_include_directories(test_kinematics_kdl PRIVATE ${kdl_parser_INCLUDE_DIRS} ${orocos_kdl_INCLUDE_DIRS})
pavise_add_test(HOST NAME test_mirror_kdl SOURCES test_mirror_kdl.cpp
                LIBS pavise_host ${kdl_parser_LIBRARIES} ${orocos_kdl_LIBRARIES} LABELS host)
target_include_directories(test_mirror_kdl PRIVATE ${kdl_parser_INCLUDE_DIRS} ${orocos_kdl_INCLUDE_DIRS})
pavise_add_test(HOST NAME test_mirror_symmetry SOURCES test_mirror_symmetry.cpp LIBS pavise_host LABELS host)
pavise_add_test(HOST NAME test_constants_fresh SOURCES test_constants_fresh.cpp LIBS pavise_host LABELS host)
pavise_add_test(HOST NAME test_hash SOURCES test_hash.cpp LIBS pavise_host LABELS host)
pavise_add_test(HOST NAME test_stereo_sensor SOURCES test_stereo_sensor.cpp LIBS pavise_host LABELS host)

# ---- CTMP preprocessing core on synthetic worlds (toy oracles; no robot) ----------------------------------------
pavise_add_test(HOST NAME test_ctmp_preprocess SOURCES test_ctmp_preprocess.cpp LIBS pavise_host LABELS host)

# ---- collision world (FCL primitives from the URDF, ACM, segment checks) ------------------------------------------
pavise_add_test(HOST NAME test_collision SOURCES test_collision.cpp LIBS pavise_host fcl LABELS host)

# ---- runtime motion check vs the collision world: model fresh and enclosing, zero misses on random configurations
# and segments, false-alarm rates (docs/collision.md, "Runtime motion check") --------------------------------------
# ctest runs a quarter of the documented case counts against FCL;
# the figures in docs/collision.md come from the binary run on its own (full counts).
pavise_add_test(NAME test_motion_check_fcl SOURCES test_motion_check_fcl.cpp SCALE 0.25 LIBS pavise_host fcl
                LABELS host)

# ---- home -> attractor paths (straight segment or OMPL RRTConnect, verified; determinism; baseline) ---------------
pavise_add_test(HOST NAME test_home_planner SOURCES test_home_planner.cpp LIBS pavise_host LABELS host)

# ---- tables: every committed table's inputs hash is what its config gives now (cheap, seconds); the committed
# regression patches are what the generator makes now, for any thread count (minutes: the full proof)
pavise_add_test(HOST NAME test_tables_fresh SOURCES test_tables_fresh.cpp LIBS pavise_host LABELS host)
pavise_add_test(HOST NAME test_table_regen SOURCES test_table_regen.cpp LIBS pavise_host LABELS host)
pavise_add_test(HOST NAME test_table_crc SOURCES test_table_crc.cpp LIBS pavise_host LABELS host)
# ---- the proof of the mirror: the direct left-arm patch against the right patch it mirrors, state for state, and
# its stored paths and clearances in the two arms' real FCL worlds (docs/tables.md, "The left patch")
pavise_add_test(HOST NAME test_left_patch
                SOURCES test_left_patch.cpp ${PROJECT_SOURCE_DIR}/gen/regression/table_patch_mirror.cpp
                        ${PROJECT_SOURCE_DIR}/gen/regression/table_patch_left.cpp
                LIBS pavise_host LABELS host)
# ---- the whole cap's exhaustive coverage check with both arms, on the two-arm patch: the halves are mirror images
pavise_add_test(HOST NAME test_whole_cap_coverage
                SOURCES test_whole_cap_coverage.cpp ${PROJECT_SOURCE_DIR}/gen/regression/table_patch_mirror.cpp
                LIBS pavise_host LABELS host)

# ---- optimize-home: mirror checks vs an independent FCL reference, determinism over threads, constraints; the host
# tools' limit-profile files (docs/tables.md, "Optimising the home"; docs/planner.md, "Limit profiles")
pavise_add_test(HOST NAME test_home_optimizer SOURCES test_home_optimizer.cpp LIBS pavise_host pavise::tables fcl
                LABELS host)

# ---- independent verification of plans: FCL along the timed trajectory, limits, continuity, the disc crosses the throw
pavise_add_test(HOST NAME test_plan_verification SOURCES test_plan_verification.cpp LIBS pavise_host LABELS host)

# ---- the 3D replay page in headless Chromium: export -> page -> screenshot not blank (node, npm ci in host_tools/replay)
find_program(PAVISE_NODE node)
if(PAVISE_NODE)
  add_test(NAME test_replay_page
           COMMAND ${PAVISE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test_replay_page.mjs --pavise $<TARGET_FILE:pavise>
                   --replay ${PROJECT_SOURCE_DIR}/host_tools/replay --work ${CMAKE_CURRENT_BINARY_DIR}/replay_page)
else()
  add_test(NAME test_replay_page COMMAND sh -c "echo 'test_replay_page: node not found (apt-get install -y nodejs npm)' >&2; exit 1")
endif()
set_tests_properties(test_replay_page PROPERTIES LABELS host TIMEOUT 300)

# ---- the evaluation end to end: a short `pavise simulate` on the default table with every baseline; it exits
# non-zero if any plan fails the independent verification or a report file cannot be written.
add_test(NAME cli_simulate_short
         COMMAND pavise simulate --throws 12 --table home_070 --quiet --markdown ${CMAKE_CURRENT_BINARY_DIR}/simulate.md
                 --json ${CMAKE_CURRENT_BINARY_DIR}/simulate.json --plots ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli_simulate_short PROPERTIES LABELS host PASS_REGULAR_EXPRESSION "\\| home_070 \\(0\\.700\\) \\| lattice [^|]*\\| [0-9]+ \\|")

# ---- every subcommand fails cleanly: bad arguments, missing inputs, unwritable outputs -> a message and a non-zero
# exit code, never an abort (cli_errors.cmake lists the cases).
add_test(NAME cli_errors
         COMMAND ${CMAKE_COMMAND} -DPAVISE=$<TARGET_FILE:pavise> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_errors.cmake)
set_tests_properties(cli_errors PROPERTIES LABELS host TIMEOUT 600)

# ---- independent verification of replans: spliced motions (current plan to the splice, then the transition) --------
pavise_add_test(HOST NAME test_replan_verification SOURCES test_replan_verification.cpp LIBS pavise_host LABELS host)

# ---- `pavise plan` / `pavise replan` JSON (samples every 10 ms), checked by a script without the library ----------
add_test(NAME cli_replan
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_replan_cli.py --pavise $<TARGET_FILE:pavise>
                 --work ${CMAKE_CURRENT_BINARY_DIR}/cli_replan)
set_tests_properties(cli_replan PROPERTIES LABELS host)

# ---- the closed loop (sensor -> policies -> executed chains -> the true object): the block score against constructed
# cases and a brute force, the chain verifier on a broken splice, 20 throws with zero verification failures ---------
pavise_add_test(HOST NAME test_closed_loop SOURCES test_closed_loop.cpp LIBS pavise_host LABELS host)

# ---- `pavise track` on a stream exported by `pavise simulate --perception stereo --export-measurements`, checked by
# a script without the library (answers per line, the landing converging to the true one, the executed samples) ----
add_test(NAME cli_track
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_track_cli.py --pavise $<TARGET_FILE:pavise>
                 --work ${CMAKE_CURRENT_BINARY_DIR}/cli_track)
set_tests_properties(cli_track PROPERTIES LABELS host)

# ---- the closed loop end to end: a short run of every policy; it exits non-zero if any executed chain fails
# verification
add_test(NAME cli_simulate_stereo_short
         COMMAND pavise simulate --perception stereo --throws 10 --detection-range 30 --quiet)
set_tests_properties(cli_simulate_stereo_short PROPERTIES LABELS host PASS_REGULAR_EXPRESSION "\\(d\\) pavise Blocker")

# ---- host-side table files (load, round trip, damaged files) and the sampled flights' statistics ----------------
pavise_add_test(HOST NAME test_table_file SOURCES test_table_file.cpp LIBS pavise_host LABELS host)
pavise_add_test(HOST NAME test_throws SOURCES test_throws.cpp LIBS pavise_host LABELS host)

# Start order under ctest -j in a fresh tree (tests/CMakeLists.txt, COST): the long host tests first. Rough seconds.
set_tests_properties(test_motion_check_fcl PROPERTIES COST 150)
set_tests_properties(test_replay_page PROPERTIES COST 60)
set_tests_properties(test_table_regen PROPERTIES COST 50)
set_tests_properties(test_collision test_home_optimizer PROPERTIES COST 15)
set_tests_properties(test_left_patch test_whole_cap_coverage PROPERTIES COST 10)
