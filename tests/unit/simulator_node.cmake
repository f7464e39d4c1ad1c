# Unit tests of the simulator node's components (simulator/node), label `unit`:
#   simulator_drive_bank     the eight drives on a virtual:// bus, real time and lockstep, the CAN log
#   simulator_latency_probe  the feedback-to-command latency and its distribution
#   simulator_simulated_plant  the plant with its sensors and brakes, its DDS samples, divergence
#   simulator_publication_schedule  which periodic publications fall due at a step
if(NOT TARGET hil_drive_bank)
  return()
endif()
hil_unit_test(simulator_drive_bank simulator_drive_bank_test.cpp hil_drive_bank)
hil_unit_test(simulator_latency_probe simulator_latency_probe_test.cpp hil_latency_probe)
hil_unit_test(simulator_simulated_plant simulator_simulated_plant_test.cpp hil_simulated_plant hil_params_loader)
hil_unit_test(simulator_publication_schedule simulator_publication_schedule_test.cpp hil_publication_schedule)
