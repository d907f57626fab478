# sim: the simulated lab. The virtual room, participant and sensors (deterministic classes), the
# world that steps them for a session (SimWorld), the planned device faults, and the two rigs
# that put the robot's drivers on emulated devices: EmulatedRig (ptys, real time) and
# LockstepRig (in-process models, virtual clock). behaviour for the SRM's rules and the action
# names (one concept, one name); runtime for the Rig seam.
eyecontact_module(sim
  SOURCES room.cpp participant.cpp sensors.cpp fault_plan.cpp lab.cpp perception.cpp sim_world.cpp
          fault_injector.cpp emulated_rig.cpp lockstep_rig.cpp head_renderer.cpp head_benchmark.cpp rendered_cameras.cpp
          pose_training.cpp
  DEPENDS eyecontact::core eyecontact::devices eyecontact::behaviour eyecontact::vision
          eyecontact::runtime)
