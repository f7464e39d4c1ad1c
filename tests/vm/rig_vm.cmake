# The distributed rig in the VM stage (docs/vm.md): `hil-rig run` with every node its own
# process, lockstep, DDS over the guest's lo and the CAN link on a real kernel's vcan0 through
# SocketCAN. Included (OPTIONAL) from tests/CMakeLists.txt, after vm/vm.cmake.
#   vm_rig  boots the guest of vm_guest and runs tests/vm/guest_rig.sh: hil-rig run --can
#           socketcan://vcan0 --out <results>/run --domain 50 --no-progress, with `candump -ta
#           -n 2000 vcan0` in the background; passes when hil-rig exits 0 and candump saw the
#           rig's frames. Then canplayer replays the first 2000 frames of the run's can.log
#           (hil-simulator --can-log) onto vcan0 while the project's CAN reader
#           (can_dbc_tool listen socketcan://vcan0) records them: it must see the same frames
#           in the same order. Results (summary.json, junit.xml, node logs, candump.txt,
#           replay_*.log, rig_vm.txt with the wall time and speed factor) in
#           <build>/vm-results/rig.
#
# Under qemu's software emulation (no KVM, 2 vCPUs with multi-threaded TCG) the rig ran the
# full default scenario (1380 s simulated) in 962 s, 1.4x real time, on the 2-core machine.
# Each system call is dear under TCG, and the factor drops to a small fraction while other jobs
# load both cores: the test is RUN_SERIAL, with a ctest TIMEOUT of 3600 s.
# By default (HIL_VM_RIG_DURATION=180) it runs the default scenario shortened to 180 simulated
# seconds (the 60 s ramp and 120 s of cruise at 1.5 m/min), which is what its checks need (the
# rig's frames on vcan0, the replay); -DHIL_VM_RIG_DURATION= (empty) runs it whole. Shortened,
# guest_rig.sh writes a copy of rig/scenarios/default.yaml with that duration_s (hil-rig has no
# duration flag) and final_depth_error_m relaxed to 30 m (a shortened dive cannot reach 40 m).
#
# The run uses a copy of rig/rig.yaml whose hil-monitor gets --node-timeout 60 (guest_rig.sh;
# the most hil-monitor accepts):
# the monitor's node timeout is wall time (3 s) but lockstep nodes publish their health every
# simulated second, so a rig slower than 1/3 of real time raises false "node stopped" CRITICAL
# alarms and fails.
#
# HIL_VM_RIG_BUILD: the build tree whose hil-rig and nodes run in the guest (default this one;
# another tree's binaries can be used without building them here).
set(HIL_VM_RIG_DURATION "180" CACHE STRING
    "vm_rig: empty runs the full default scenario; N runs it shortened to N simulated seconds")
set(HIL_VM_RIG_TIMEOUT 3600 CACHE STRING "vm_rig: ctest TIMEOUT, s")
set(HIL_VM_RIG_BUILD "" CACHE PATH "vm_rig: build tree with rig/hil-rig and bin/ (empty: this one)")

set(_hil_vm_rig_args --domain 50)
if(NOT "${HIL_VM_RIG_DURATION}" STREQUAL "")
  list(APPEND _hil_vm_rig_args --duration ${HIL_VM_RIG_DURATION})
endif()
if(HIL_VM_RIG_BUILD)
  set(_hil_vm_rig_build ${HIL_VM_RIG_BUILD})
  set(_hil_vm_rig_exe ${HIL_VM_RIG_BUILD}/rig/hil-rig)
else()
  set(_hil_vm_rig_build ${CMAKE_BINARY_DIR})
  set(_hil_vm_rig_exe "$<$<TARGET_EXISTS:hil-rig>:$<TARGET_FILE:hil-rig>>")
endif()
# qemu's limit fires before ctest's, and hil-rig's (in the guest) before qemu's, so a slow run
# ends with the guest's own report rather than a killed VM.
math(EXPR _hil_vm_rig_qemu_limit "${HIL_VM_RIG_TIMEOUT} - 20")
math(EXPR _hil_vm_rig_rig_limit "${HIL_VM_RIG_TIMEOUT} - 80")

add_test(NAME vm_rig
         COMMAND ${CMAKE_COMMAND} -E env
                 HIL_VM_CACHE=${CMAKE_BINARY_DIR}/vm-cache
                 HIL_VM_RESULTS=${CMAKE_BINARY_DIR}/vm-results/rig
                 HIL_VM_TIMEOUT=${_hil_vm_rig_qemu_limit}
                 HIL_VM_MEM=2048
                 HIL_VM_SMP=2
                 HIL_RIG_VM_TIMEOUT=${_hil_vm_rig_rig_limit}
                 "HIL_RIG=${_hil_vm_rig_exe}"
                 bash ${CMAKE_CURRENT_LIST_DIR}/run_in_vm.sh ${CMAKE_CURRENT_LIST_DIR}/guest_rig.sh
                 --build ${_hil_vm_rig_build} ${_hil_vm_rig_args}
         WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
set_tests_properties(vm_rig PROPERTIES LABELS vm TIMEOUT ${HIL_VM_RIG_TIMEOUT} RUN_SERIAL TRUE
                     FIXTURES_REQUIRED vm_guest)

# vm_faultbox: a CAN fault through hil-faultbox between vcan0 (the simulator's drives) and vcan1
# (the speed controller), lockstep, with candump on both interfaces: the frames missing on one
# side are the frames the fault box reports lost (tests/vm/guest_faultbox.sh, docs/vm.md).
add_test(NAME vm_faultbox
         COMMAND ${CMAKE_COMMAND} -E env
                 HIL_VM_CACHE=${CMAKE_BINARY_DIR}/vm-cache
                 HIL_VM_RESULTS=${CMAKE_BINARY_DIR}/vm-results/faultbox
                 HIL_VM_TIMEOUT=880
                 HIL_VM_MEM=2048
                 HIL_VM_SMP=2
                 bash ${CMAKE_CURRENT_LIST_DIR}/run_in_vm.sh ${CMAKE_CURRENT_LIST_DIR}/guest_faultbox.sh
                 --build ${_hil_vm_rig_build}
         WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
set_tests_properties(vm_faultbox PROPERTIES LABELS vm TIMEOUT 900 RUN_SERIAL TRUE FIXTURES_REQUIRED vm_guest)
