// The problem of a fit (phase 1 of FitObservations, fit.h): its flights,
// parameter blocks and residual blocks, as a ceres::Problem, and the one
// place where every residual is evaluated for the analysis.
//
// One residual block per flight and kind of observation (MODEL.md 10: a
// flight is one simulation): endpoints (endpoint_residual.h), world points
// (world_point_residual.h), each on the flight's coefficient block and launch
// block; static rows (static_residual.h) on the coefficient block alone; pixels (pixel_residual.h)
// per flight and camera, on the camera's block too; and one per Gaussian prior on a free launch or
// camera quantity (prior_residual.h). Each functor is wrapped in a CachedCostFunction, so that the
// Jacobian at the solution is computed once for the solver, the identifiability check and the
// covariance.
#ifndef AEROFIT_FIT_FIT_PROBLEM_H_
#define AEROFIT_FIT_FIT_PROBLEM_H_

#include <ceres/ceres.h>

#include <deque>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "aerofit/fit/fit.h"
#include "aerofit/fit/parameter_block.h"
#include "aerofit/fit/residual_weights.h"

namespace aerofit {

// Above this many free parameters (many flights, each with launch
// nuisances) the solver eliminates the launch blocks by a Schur complement,
// and the identifiability and covariance use sparse methods.
constexpr int kLargeProblem = 150;

// One flight of a fit.
struct FitFlight {
  const Observations* file = nullptr;
  // The flight's observations (for prism bodies a copy on fixed steps).
  const FlightObservations* observations = nullptr;
  std::string block;  // the key of its coefficient block
};

enum class ObservationKind { kEndpoints, kPoints, kPixels, kPrior, kSceneFact, kStatic };

// What one residual measures: an endpoint [m or s], a coordinate of a world
// point [m], of a pixel [px], or an apparent size [px]; a prior, a scene
// fact (scene_fact_residual.h), or a static row's coefficient
// (static_residual.h).
enum class ResidualQuantity { kEndpoint, kPoint, kPixel, kSize, kPrior, kSceneFact, kStatic };
constexpr int kResidualQuantityCount = 7;

// One residual block of the problem, and what it measures.
struct ResidualBlock {
  ceres::ResidualBlockId id = nullptr;
  int flight = 0;  // -1 for a camera prior
  ObservationKind kind = ObservationKind::kEndpoints;
  std::shared_ptr<ResidualWeights> weights;  // robust weights; null for priors
  // The observation of each residual (an index into `weights` and
  // `source`), and the index in the flight's list (endpoints, points or
  // pixels) of each observation.
  std::vector<int> observation_of;
  std::vector<int> source;
  std::vector<ResidualQuantity> quantity;  // of each residual
  std::vector<double> sigma;               // of each residual, in its units
  int camera_block = -1;                   // pixels: index in blocks()

  int num_residuals() const { return static_cast<int>(observation_of.size()); }
};

class FitProblem {
 public:
  // Collects the flights (names must be unique; prism bodies fly on fixed
  // steps), makes the coefficient blocks (sorted by key) and the launch
  // blocks (in flight order) with their start values, marks what is free
  // (free_parameters.h) and adds the residual blocks. Throws InputError.
  FitProblem(const std::vector<Observations>& observations, const FitSettings& settings);
  FitProblem(const FitProblem&) = delete;
  FitProblem& operator=(const FitProblem&) = delete;

  ceres::Problem& problem() { return *problem_; }
  const std::vector<FitFlight>& flights() const { return flights_; }
  MagnusLaw magnus_law() const { return law_; }
  const std::set<std::string>& objects() const { return objects_; }
  const std::set<std::string>& families() const { return families_; }

  // Coefficient blocks first, then the launch blocks, then the cameras.
  std::deque<ParameterBlock>& blocks() { return blocks_; }
  const std::deque<ParameterBlock>& blocks() const { return blocks_; }
  ParameterBlock& launch(int flight) { return blocks_[first_launch_ + flight]; }
  const ParameterBlock& launch(int flight) const { return blocks_[first_launch_ + flight]; }
  ParameterBlock* coefficients(const std::string& key);
  const ParameterBlock* coefficients(const std::string& key) const;
  int coefficient_block_count() const { return first_launch_; }
  // Camera blocks: blocks()[first_camera() ...].
  int first_camera() const { return first_camera_; }
  // The block of camera `camera` of observations file `file`, or -1.
  int camera_block(int file, int camera) const;
  // The camera of a camera block with its current values.
  CameraModel FittedCamera(int block) const;
  const std::vector<ResidualBlock>& residual_blocks() const { return residual_blocks_; }
  // The blocks shared by flights (coefficients, cameras: every block but the
  // launches), whose covariance with every block a large problem computes.
  std::set<const double*> SharedBlocks() const;
  // The observation files, in the order of ParameterBlock::file.
  const std::vector<const Observations*>& files() const { return files_; }
  std::vector<ResidualBlock>& residual_blocks() { return residual_blocks_; }

  // Makes the block constant, or variable with a subset manifold over its
  // fixed and held entries.
  void ApplyFreeMask(ParameterBlock& block);
  // Blocks in the problem with a free, not held entry (the solver's
  // variables), in covariance order.
  std::vector<double*> VariableBlocks();
  // The free parameters in covariance order (value and sigma unset).
  std::vector<FitParameter> FreeParameters();

  // Residuals (observations and priors) and the 1/2 chi-square with the
  // robust weights applied.
  int ObservationCount() const;
  double Cost();
  // Every residual at the current parameters, in sigmas with the robust
  // weights removed: [residual block][residual].
  std::vector<std::vector<double>> NormalisedResiduals();

  // The scenario of flight k with the blocks' current values.
  Scenario FittedScenario(int flight) const;
  // "cell_average", "centroid" or "mixed".
  std::string LiftSignName() const;

  SimulationCounter& counter() { return *counter_; }
  // Warnings of the set-up (a fixed cl of a surface block).
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  void CollectFlights(const std::vector<Observations>& observations, CoefficientSharing sharing);
  void ChooseMagnusLaw(const FitSettings& settings);
  void MakeBlocks(const FitSettings& settings);
  void AddResidualBlocks(const FitSettings& settings);
  void SetBoundsAndMasks();

  std::vector<FitFlight> flights_;
  std::deque<FlightObservations> fixed_step_copies_;  // stable addresses
  std::set<std::string> objects_, families_;
  MagnusLaw law_ = MagnusLaw::kPaper;
  std::deque<ParameterBlock> blocks_;
  int first_launch_ = 0, first_camera_ = 0;
  std::vector<const Observations*> files_;
  std::map<std::pair<int, int>, int> camera_blocks_;  // (file, camera) -> block
  std::map<std::string, int> coefficient_index_;
  std::vector<ResidualBlock> residual_blocks_;
  std::shared_ptr<SimulationCounter> counter_ = std::make_shared<SimulationCounter>();
  std::unique_ptr<ceres::Problem> problem_;
  std::vector<std::string> warnings_;
};

}  // namespace aerofit

#endif  // AEROFIT_FIT_FIT_PROBLEM_H_
