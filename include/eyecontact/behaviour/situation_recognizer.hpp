#pragma once
// SRM: classifies the target's viewing situation from head and body observations (issue 6).
// Deterministic; runs on the srm thread (or inline in lockstep simulation).

#include "eyecontact/core/observations.hpp"

namespace eyecontact {

class SituationRecognizer {
 public:
  virtual ~SituationRecognizer() = default;
  virtual void on_bodies(const BodySet& bodies) = 0;
  virtual void on_head(const HeadObservation& head) = 0;
  // The estimate after the observations so far; called once per processed batch.
  virtual SituationEstimate estimate(Nanos now) = 0;
};

}  // namespace eyecontact
