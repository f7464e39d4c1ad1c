# Fault injection: the plan in scenario files, what the simulator's fault insertion unit does,
# and how the monitor judges the controllers' reactions.
hil_unit_test(fault_plan fault_plan_test.cpp hil_scenario hil_alarm_names hil_idl)
hil_unit_test(fault_injector fault_injector_test.cpp hil_fault_injector hil_world_model hil_world hil_params_loader)
hil_unit_test(monitor_reactions monitor_reactions_test.cpp hil_reactions hil_idl)
hil_unit_test(winch_supervisor winch_supervisor_test.cpp hil_winch_supervisor)
hil_unit_test(can_fault_stage can_fault_stage_test.cpp hil_can_fault_stage)
hil_unit_test(dds_fault_stage dds_fault_stage_test.cpp hil_dds_fault_stage)
