// The fit behind tools/fit_bone_rank.cpp: a softmax over each shell's candidates and "none",
// fitted to put its mass on the candidates that move the shell right (or on "none" where no
// candidate does); leave-one-model-out cross-validation; a calibration of the winner's
// probability; and the figures and the parameters file.
#pragma once

#include <string>
#include <vector>

#include "framework/skeleton.h"
#include "skinning/bone_rank_model.h"

namespace autorig::fit_rank {

struct LabelledShell {
  bone_rank::ShellCandidates candidates;
  std::vector<char> good;  // per candidate: giving the shell to it moves it right
  bool rigid = false;      // the artist's weights put 95% or more of it on one joint
};

struct Model {
  std::string name;
  Skeleton skeleton;
  std::vector<LabelledShell> shells;
};

struct Fit {
  bone_rank::Parameters parameters;  // fitted on every model, calibrated on the cross-validation
  std::string report;                // cross-validated and in-sample figures, per model and total
  std::string errors;                // the rigid shells the cross-validation got wrong
};

Fit fit_all(const std::vector<Model>& models);

// How the cross-validated share of rigid shells that move right grows with the training data:
// each model is decided by trees fitted on n of the other models, drawn at random (`repeats` draws
// per n, the same on every run), for n from 2 to all the others; one line per n, and the points
// gained per doubling of n. Whether the default's shortfall is the method or the size of the
// corpus is what it tells (docs/rigid-skinning.md).
std::string learning_curve(const std::vector<Model>& models, int repeats);

// The text of bone_rank_parameters.inc.
std::string parameters_text(const bone_rank::Parameters& parameters,
                            const std::vector<Model>& models);

}  // namespace autorig::fit_rank
