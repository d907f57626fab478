# behaviour (SRM, ECM): situation rules, the eye-contact state machine, method ladders.
# Plain inputs and outputs only (observations, commands, records): nothing here needs tracking,
# vision or output yet, so it links core alone (floors: core ← … ← behaviour).
eyecontact_module(behaviour
  SOURCES srm.cpp method_table.cpp fsm.cpp states.cpp motion_plan.cpp
  DEPENDS eyecontact::core yaml-cpp fmt::fmt)
