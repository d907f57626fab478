eyecontact_test(test_behaviour
  SOURCES test_srm.cpp test_method_table.cpp test_fsm.cpp test_motion_plan.cpp
  DEPENDS eyecontact::behaviour nlohmann_json::nlohmann_json)
# Its own binary: it replaces the global operator new.
eyecontact_test(test_behaviour_no_alloc
  SOURCES test_no_alloc.cpp
  DEPENDS eyecontact::behaviour)
# GCC sees our operator delete free()ing what the (replaced) operator new malloc()ed.
target_compile_options(test_behaviour_no_alloc PRIVATE -Wno-mismatched-new-delete)
