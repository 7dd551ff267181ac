#include "aerofit/fit/fit_problem.h"

#include <algorithm>
#include <cmath>

#include "aerofit/camera/camera_parameters.h"
#include "aerofit/core/error.h"
#include "aerofit/fit/endpoint_residual.h"
#include "aerofit/fit/free_parameters.h"
#include "aerofit/fit/launch_parameters.h"
#include "aerofit/fit/pixel_residual.h"
#include "aerofit/fit/prior_residual.h"
#include "aerofit/fit/scene_fact_residual.h"
#include "aerofit/fit/spin_prior_residual.h"
#include "aerofit/fit/static_residual.h"
#include "aerofit/fit/world_point_residual.h"
#include "cached_cost_function.h"

namespace aerofit {
namespace {

// The fixed step of a prism body in a fit (see CollectFlights).
double FitStepFor(const Scenario& s) {
  constexpr double kMaxStep = 4e-3, kMaxTurn = 0.4;  // s, rad per step
  const double spin = s.launch.spin.norm();
  return spin * kMaxStep > kMaxTurn ? kMaxTurn / spin : kMaxStep;
}

}  // namespace

FitProblem::FitProblem(const std::vector<Observations>& observations, const FitSettings& settings) {
  CollectFlights(observations, settings.sharing);
  ChooseMagnusLaw(settings);
  MakeBlocks(settings);
  AddResidualBlocks(settings);
  SetBoundsAndMasks();
}

void FitProblem::CollectFlights(const std::vector<Observations>& observations,
                                CoefficientSharing sharing) {
  for (const Observations& o : observations) files_.push_back(&o);
  for (const Observations& o : observations) {
    for (const FlightObservations& f : o.flights) {
      families_.insert(FamilyName(f.scenario.body.family()));
      objects_.insert(f.object);
      const std::string block =
          sharing == CoefficientSharing::kFamily ? FamilyName(f.scenario.body.family()) : f.object;
      flights_.push_back({&o, &f, block});
    }
  }
  if (flights_.empty()) throw InputError("no flights to fit");
  std::set<std::string> names;
  for (const FitFlight& f : flights_) {
    if (!names.insert(f.observations->name).second) {
      throw InputError(f.observations->source + ": flight name '" + f.observations->name +
                       "' appears in more than one file; names must be unique");
    }
  }
  // Prism bodies fly on fixed steps in a fit (unless their scenario sets a
  // step): on a spinning disc the adaptive controller's accept/reject
  // sequence changes with tiny parameter changes, a discrete decision that
  // leaves the solver chasing noise; on fixed steps the flight is a smooth
  // function of the parameters (with the cell-average lift sign). The step
  // is 4 ms, or less so that the disc turns at most 0.4 rad per step: against
  // 0.25 ms steps that moves the paper's F1 and F2 landings by 46 and 62 um
  // and a 2 s track at 27 fps by 27 um RMS (docs/MODEL_NOTES.md).
  for (FitFlight& f : flights_) {
    if (f.observations->scenario.body.family() == ElementFamily::kSurface) continue;
    FlightObservations& copy = fixed_step_copies_.emplace_back(*f.observations);
    if (copy.scenario.options.integrator.fixed_step <= 0.0) {
      copy.scenario.options.integrator.fixed_step = FitStepFor(copy.scenario);
      // On these steps DOPRI5 is as accurate as DOP853 at half the cost
      // (the moment is rough at the cell level; docs/PERFORMANCE.md).
      copy.scenario.options.integrator.method = IntegratorMethod::kDormandPrince5;
    }
    f.observations = &copy;
  }
}

void FitProblem::ChooseMagnusLaw(const FitSettings& settings) {
  // The settings' law, else the scenarios' (they must agree).
  law_ = flights_.front().observations->scenario.coefficients.magnus_law;
  if (settings.magnus_law) {
    law_ = *settings.magnus_law;
    return;
  }
  for (const FitFlight& f : flights_) {
    if (f.observations->scenario.coefficients.magnus_law != law_) {
      throw InputError(f.observations->source +
                       ": scenarios disagree on magnus_law; choose one with --magnus-law");
    }
  }
}

void FitProblem::MakeBlocks(const FitSettings& settings) {
  // Coefficient blocks, sorted by key; start values from the first flight
  // of each.
  std::map<std::string, const FitFlight*> first_of;
  for (const FitFlight& f : flights_) {
    auto [it, inserted] = first_of.emplace(f.block, &f);
    if (!inserted && it->second->observations->scenario.body.family() !=
                         f.observations->scenario.body.family()) {
      throw InputError(f.observations->source + ": object '" + f.observations->object +
                       "' has flights of both element families");
    }
    // Flights that share a block share its laws' shape (not their values:
    // the first flight's are the start).
    if (!inserted && !it->second->observations->scenario.coefficients.laws.SameShape(
                         f.observations->scenario.coefficients.laws)) {
      throw InputError(f.observations->source + ": flight '" + f.observations->name +
                       "' shares the coefficients of '" + f.block + "' with flight '" +
                       it->second->observations->name +
                       "' but not their laws (form, group, knots): give every flight of a "
                       "family (or object, with --per-object) the same laws");
    }
  }
  for (const auto& [key, f] : first_of) {
    const auto c = CoefficientBlockOf(f->observations->scenario);
    ParameterBlock& b = blocks_.emplace_back(BlockKind::kCoefficients, key,
                                             std::vector<double>(c.begin(), c.end()));
    b.family = f->observations->scenario.body.family();
    for (int i = 0; i < b.size(); ++i) {
      b.names.push_back(CoefficientEntryName(f->observations->scenario, i));
      b.bounded.push_back(CoefficientBoundedAtZero(f->observations->scenario, i));
    }
    coefficient_index_[key] = static_cast<int>(blocks_.size()) - 1;
  }
  first_launch_ = static_cast<int>(blocks_.size());
  for (std::size_t k = 0; k < flights_.size(); ++k) {
    auto l = LaunchBlockOf(flights_[k].observations->scenario);
    l[kT0] = flights_[k].observations->t0;
    ParameterBlock& b = blocks_.emplace_back(BlockKind::kLaunch, flights_[k].observations->name,
                                             std::vector<double>(l.begin(), l.end()));
    b.flight = static_cast<int>(k);
  }
  // A block for every camera some flight's pixels were seen by. A name used
  // by cameras of two files gets the file's number too.
  first_camera_ = static_cast<int>(blocks_.size());
  std::map<std::string, int> name_count;
  std::set<std::pair<int, int>> used;
  for (const FitFlight& f : flights_) {
    const int fi =
        static_cast<int>(std::find(files_.begin(), files_.end(), f.file) - files_.begin());
    for (const PixelObservation& p : f.observations->pixels) {
      if (used.insert({fi, p.camera}).second) ++name_count[f.file->cameras[p.camera].name];
    }
  }
  for (const auto& [fi, ci] : used) {
    const CameraModel& cam = files_[fi]->cameras[ci];
    const auto c = CameraBlockOf(cam);
    const std::string key =
        "camera." + cam.name + (name_count[cam.name] > 1 ? "@" + std::to_string(fi + 1) : "");
    ParameterBlock& b =
        blocks_.emplace_back(BlockKind::kCamera, key, std::vector<double>(c.begin(), c.end()));
    b.file = fi;
    b.camera = ci;
    camera_blocks_[{fi, ci}] = static_cast<int>(blocks_.size()) - 1;
  }
  warnings_ = MarkFreeParameters(settings.free, this);
  // A spin_prior holds the magnitude and the axis of the spin: it needs all
  // three entries free. On a spin fixed, or free only in part, it is dropped
  // (as a prior on a fixed value is), and said.
  std::vector<std::string> dropped;
  for (std::size_t k = 0; k < flights_.size(); ++k) {
    const FlightObservations& f = *flights_[k].observations;
    const ParameterBlock& b = launch(static_cast<int>(k));
    if (f.spin_prior && !(b.free[kSpinX] && b.free[kSpinY] && b.free[kSpinZ])) {
      dropped.push_back(f.name + " (" + f.spin_prior->key + ")");
    }
  }
  if (!dropped.empty()) {
    warnings_.push_back(
        std::to_string(dropped.size()) + " flight(s) have a spin_prior but a spin not free as a " +
        "whole (spin_x, spin_y and spin_z): the prior is dropped there (" + dropped.front() +
        (dropped.size() > 1 ? ", ..." : "") + "); free `spin` to apply it");
  }
  for (int i = 0; i < first_launch_; ++i) {
    ParameterBlock& b = blocks_[i];
    for (int e = 0; e < b.size(); ++e) {
      if (b.free[e]) b.value[e] *= settings.start_factor;
    }
  }
}

void FitProblem::AddResidualBlocks(const FitSettings& settings) {
  ceres::Problem::Options popts;
  popts.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  popts.manifold_ownership = ceres::TAKE_OWNERSHIP;
  problem_ = std::make_unique<ceres::Problem>(popts);
  const Differentiation diff = settings.differentiation;
  for (std::size_t k = 0; k < flights_.size(); ++k) {
    const FlightObservations& f = *flights_[k].observations;
    const int flight = static_cast<int>(k);
    double* cb = coefficients(flights_[k].block)->data();
    ParameterBlock& launch_block = launch(flight);
    double* lb = launch_block.data();
    // One block; `per` residuals per observation of `quantity` and `sigma`.
    auto add = [&](ceres::ResidualBlockId id, ObservationKind kind,
                   std::shared_ptr<ResidualWeights> w, std::vector<int> source) {
      ResidualBlock r;
      r.id = id;
      r.flight = flight;
      r.kind = kind;
      r.weights = w;
      r.source = std::move(source);
      return &residual_blocks_.emplace_back(std::move(r));
    };
    auto identity = [](std::size_t n) {
      std::vector<int> v(n);
      for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<int>(i);
      return v;
    };
    if (!f.endpoints.empty()) {
      auto w = std::make_shared<ResidualWeights>(f.endpoints.size());
      ResidualBlock* r = add(
          problem_->AddResidualBlock(
              new CachedCostFunction(
                  EndpointResidual::Create(&f.scenario, law_, f.endpoints, w, counter_, diff), w),
              nullptr, cb, lb),
          ObservationKind::kEndpoints, w, identity(f.endpoints.size()));
      for (std::size_t o = 0; o < f.endpoints.size(); ++o) {
        for (int c = 0; c < f.endpoints[o].residual_count(); ++c) {
          r->observation_of.push_back(static_cast<int>(o));
          r->quantity.push_back(ResidualQuantity::kEndpoint);
          r->sigma.push_back(f.endpoints[o].sigma);
        }
      }
    }
    if (!f.points.empty()) {
      auto w = std::make_shared<ResidualWeights>(f.points.size());
      ResidualBlock* r = add(
          problem_->AddResidualBlock(
              new CachedCostFunction(
                  WorldPointResidual::Create(&f.scenario, law_, f.points, w, counter_, diff), w),
              nullptr, cb, lb),
          ObservationKind::kPoints, w, identity(f.points.size()));
      for (std::size_t o = 0; o < f.points.size(); ++o) {
        for (int c = 0; c < 3; ++c) {
          r->observation_of.push_back(static_cast<int>(o));
          r->quantity.push_back(ResidualQuantity::kPoint);
          r->sigma.push_back(f.points[o].sigma);
        }
      }
    }
    // Wind-tunnel rows: the coefficients alone, no flight.
    if (!f.statics.empty()) {
      auto w = std::make_shared<ResidualWeights>(f.statics.size());
      ResidualBlock* r =
          add(problem_->AddResidualBlock(
                  new CachedCostFunction(
                      StaticResidual::Create(&f.scenario, law_, f.statics, w, diff), w),
                  nullptr, cb),
              ObservationKind::kStatic, w, identity(f.statics.size()));
      for (std::size_t o = 0; o < f.statics.size(); ++o) {
        r->observation_of.push_back(static_cast<int>(o));
        r->quantity.push_back(ResidualQuantity::kStatic);
        r->sigma.push_back(f.statics[o].sigma);
      }
    }
    // Pixels: one block per camera that saw the flight.
    const int fi = static_cast<int>(std::find(files_.begin(), files_.end(), flights_[k].file) -
                                    files_.begin());
    std::map<int, std::vector<int>> by_camera;
    for (std::size_t i = 0; i < f.pixels.size(); ++i) {
      by_camera[f.pixels[i].camera].push_back(static_cast<int>(i));
    }
    for (const auto& [camera, indices] : by_camera) {
      const int block = camera_block(fi, camera);
      std::vector<PixelObservation> pixels;
      for (int i : indices) pixels.push_back(f.pixels[i]);
      auto w = std::make_shared<ResidualWeights>(pixels.size());
      const bool sphere = f.scenario.body.kind == BodyKind::kSphere;
      ResidualBlock* r =
          add(problem_->AddResidualBlock(
                  new CachedCostFunction(
                      PixelResidual::Create(&f.scenario, law_, &flights_[k].file->cameras[camera],
                                            pixels, w, counter_, diff),
                      w),
                  nullptr, cb, lb, blocks_[block].data()),
              ObservationKind::kPixels, w, indices);
      r->camera_block = block;
      for (std::size_t o = 0; o < pixels.size(); ++o) {
        for (int c = 0; c < 2; ++c) {
          r->observation_of.push_back(static_cast<int>(o));
          r->quantity.push_back(ResidualQuantity::kPixel);
          r->sigma.push_back(pixels[o].sigma_px);
        }
        if (sphere && pixels[o].has_radius()) {
          r->observation_of.push_back(static_cast<int>(o));
          r->quantity.push_back(ResidualQuantity::kSize);
          r->sigma.push_back(pixels[o].sigma_radius_px);
        }
      }
    }
    for (const auto& [name, prior] : f.priors) {
      const int i = LaunchIndicesOf(name)[0];
      if (!launch_block.free[i]) continue;  // a prior on a fixed value is moot
      ResidualBlock* r =
          add(problem_->AddResidualBlock(
                  LaunchPriorResidual::Create(i, prior.mean, prior.sigma, diff), nullptr, lb),
              ObservationKind::kPrior, nullptr, {0});
      r->observation_of = {0};
      r->quantity = {ResidualQuantity::kPrior};
      r->sigma = {prior.sigma};
    }
    // A measured spin with its error: only on a spin that is free as a
    // whole (its magnitude and axis need all three entries).
    if (f.spin_prior && launch_block.free[kSpinX] && launch_block.free[kSpinY] &&
        launch_block.free[kSpinZ]) {
      auto* functor = new SpinPriorResidual(
          *f.spin_prior, MakeSpinPriorFrame(*f.spin_prior, LaunchDirectionInSpinFrame(f.scenario)));
      ResidualBlock* r = add(
          problem_->AddResidualBlock(
              MakeCostFunction<SpinPriorResidual, kLaunchBlockSize>(functor, 3, diff), nullptr, lb),
          ObservationKind::kPrior, nullptr, {0});
      r->observation_of = {0, 0, 0};
      r->quantity.assign(3, ResidualQuantity::kPrior);
      r->sigma = {functor->sigma(0), functor->sigma(1), functor->sigma(2)};
    }
  }
  // The smoothness of spline laws: a prior on each second difference of a
  // spline's values that has a free value in it.
  for (int b = 0; b < first_launch_; ++b) {
    ParameterBlock& block = blocks_[b];
    const FitFlight* first = nullptr;
    for (const FitFlight& f : flights_) {
      if (f.block == block.key) {
        first = &f;
        break;
      }
    }
    const CoefficientLaws& laws = first->observations->scenario.coefficients.laws;
    if (!laws.active || block.family == ElementFamily::kLumped) continue;
    for (const CoefficientLaw& law : laws.law) {
      if (law.form != LawForm::kSpline || law.smoothness <= 0.0) continue;
      for (int j = law.offset + 1; j + 1 < law.offset + law.ParameterCount(); ++j) {
        if (!block.free[j - 1] && !block.free[j] && !block.free[j + 1]) continue;
        ResidualBlock r;
        r.id = problem_->AddResidualBlock(SmoothnessPriorResidual::Create(j, law.smoothness, diff),
                                          nullptr, block.data());
        r.flight = -1;
        r.kind = ObservationKind::kPrior;
        r.observation_of = {0};
        r.source = {j};
        r.quantity = {ResidualQuantity::kPrior};
        r.sigma = {law.smoothness};
        residual_blocks_.push_back(std::move(r));
      }
    }
  }
  // Priors on free camera quantities.
  for (int b = first_camera_; b < static_cast<int>(blocks_.size()); ++b) {
    ParameterBlock& cam = blocks_[b];
    const auto priors = files_[cam.file]->camera_priors.find(cam.camera);
    if (priors == files_[cam.file]->camera_priors.end()) continue;
    for (const auto& [i, prior] : priors->second) {
      if (!cam.free[i]) continue;
      ResidualBlock r;
      r.id = problem_->AddResidualBlock(
          CameraPriorResidual::Create(i, prior.mean, prior.sigma, diff), nullptr, cam.data());
      r.flight = -1;
      r.kind = ObservationKind::kPrior;
      r.observation_of = {0};
      r.source = {i};
      r.quantity = {ResidualQuantity::kPrior};
      r.sigma = {prior.sigma};
      residual_blocks_.push_back(std::move(r));
    }
    // Facts clicked in this camera's frames (a vertical line, the horizon,
    // two plane points), whether or not the camera is free: against a fixed
    // camera they still say how well it agrees.
    const std::vector<SceneFactObservation>& facts = files_[cam.file]->scene_facts;
    for (std::size_t k = 0; k < facts.size(); ++k) {
      if (facts[k].camera != cam.camera) continue;
      auto* functor =
          new SceneFactResidual(&files_[cam.file]->cameras[cam.camera], facts[k], cam.data());
      ResidualBlock r;
      r.id = problem_->AddResidualBlock(MakeCostFunction<SceneFactResidual, kCameraBlockSize>(
                                            functor, facts[k].residual_count(), diff),
                                        nullptr, cam.data());
      r.flight = -1;
      r.kind = ObservationKind::kSceneFact;
      r.camera_block = b;
      for (int i = 0; i < facts[k].residual_count(); ++i) {
        r.observation_of.push_back(0);
        r.source.push_back(static_cast<int>(k));
        r.quantity.push_back(ResidualQuantity::kSceneFact);
        r.sigma.push_back(functor->sigma()[i]);
      }
      residual_blocks_.push_back(std::move(r));
    }
  }
}

void FitProblem::SetBoundsAndMasks() {
  for (ParameterBlock& b : blocks_) {
    if (!problem_->HasParameterBlock(b.data())) continue;
    ApplyFreeMask(b);
    if (problem_->IsParameterBlockConstant(b.data())) continue;
    for (int i = 0; i < b.size(); ++i) {
      if (!b.free[i]) continue;
      // Coefficients are >= 0 (held there by bounded_solve.h; a lumped
      // block's CD0, CDa only), so is the
      // launch speed; a focal length is at least a pixel.
      if (b.BoundedAtZero(i) ||
          (b.kind == BlockKind::kLaunch && (i == kSpeed || i == kGravity || i == kRho))) {
        problem_->SetParameterLowerBound(b.data(), i, 0.0);
      }
      if (b.kind == BlockKind::kCamera && i == kFocal) {
        problem_->SetParameterLowerBound(b.data(), i, 1.0);
      }
      // A free t0 stays in the gap before the first frame used: the launch
      // cannot run away along the track.
      if (b.kind == BlockKind::kLaunch && i == kT0) {
        const auto& bounds = flights_[b.flight].observations->t0_bounds;
        if (bounds && bounds->first < bounds->second) {
          problem_->SetParameterLowerBound(b.data(), i, bounds->first);
          problem_->SetParameterUpperBound(b.data(), i, bounds->second);
        }
      }
    }
  }
}

std::set<const double*> FitProblem::SharedBlocks() const {
  std::set<const double*> shared;
  for (const ParameterBlock& b : blocks_) {
    if (b.kind != BlockKind::kLaunch) shared.insert(b.data());
  }
  return shared;
}

int FitProblem::camera_block(int file, int camera) const {
  const auto it = camera_blocks_.find({file, camera});
  return it == camera_blocks_.end() ? -1 : it->second;
}

CameraModel FitProblem::FittedCamera(int block) const {
  const ParameterBlock& b = blocks_[block];
  return CameraWithBlock(files_[b.file]->cameras[b.camera], b.data());
}

ParameterBlock* FitProblem::coefficients(const std::string& key) {
  auto it = coefficient_index_.find(key);
  return it == coefficient_index_.end() ? nullptr : &blocks_[it->second];
}

const ParameterBlock* FitProblem::coefficients(const std::string& key) const {
  auto it = coefficient_index_.find(key);
  return it == coefficient_index_.end() ? nullptr : &blocks_[it->second];
}

void FitProblem::ApplyFreeMask(ParameterBlock& b) {
  double* d = b.data();
  if (!problem_->HasParameterBlock(d)) return;
  std::vector<int> fixed;
  for (int i = 0; i < b.size(); ++i) {
    if (!b.free[i] || b.held[i]) fixed.push_back(i);
  }
  if (static_cast<int>(fixed.size()) == b.size()) {
    problem_->SetParameterBlockConstant(d);
    return;
  }
  problem_->SetParameterBlockVariable(d);
  problem_->SetManifold(d, fixed.empty() ? nullptr : new ceres::SubsetManifold(b.size(), fixed));
}

std::vector<double*> FitProblem::VariableBlocks() {
  std::vector<double*> out;
  for (ParameterBlock& b : blocks_) {
    if (problem_->HasParameterBlock(b.data()) && !problem_->IsParameterBlockConstant(b.data())) {
      out.push_back(b.data());
    }
  }
  return out;
}

std::vector<FitParameter> FitProblem::FreeParameters() {
  std::vector<FitParameter> out;
  for (ParameterBlock& b : blocks_) {
    if (!problem_->HasParameterBlock(b.data()) || !b.AnyFree()) continue;
    for (int i = 0; i < b.size(); ++i) {
      if (b.free[i]) {
        FitParameter p;
        p.name = b.ParameterName(i);
        p.block = b.key;
        p.index = i;
        p.coefficient = b.kind == BlockKind::kCoefficients;
        p.camera = b.kind == BlockKind::kCamera;
        out.push_back(p);
      }
    }
  }
  return out;
}

int FitProblem::ObservationCount() const {
  int n = 0;
  for (const FitFlight& f : flights_) n += f.observations->observation_count();
  for (const ResidualBlock& r : residual_blocks_) {
    if (r.kind == ObservationKind::kPrior || r.kind == ObservationKind::kSceneFact) {
      n += r.num_residuals();
    }
  }
  return n;
}

double FitProblem::Cost() {
  double cost = 0.0;
  problem_->Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
  return cost;
}

std::vector<std::vector<double>> FitProblem::NormalisedResiduals() {
  std::vector<std::vector<double>> out;
  out.reserve(residual_blocks_.size());
  for (const ResidualBlock& r : residual_blocks_) {
    std::vector<double> res(r.num_residuals(), 0.0);
    double cost = 0.0;
    problem_->EvaluateResidualBlock(r.id, false, &cost, res.data(), nullptr);
    for (int j = 0; j < r.num_residuals(); ++j) {
      const double w = r.weights ? r.weights->weight[r.observation_of[j]] : 1.0;
      res[j] /= w;
    }
    out.push_back(std::move(res));
  }
  return out;
}

Scenario FitProblem::FittedScenario(int flight) const {
  const FitFlight& f = flights_[flight];
  const ParameterBlock& c = blocks_[coefficient_index_.at(f.block)];
  return ScenarioWithBlocks(f.observations->scenario, law_, c.data(), launch(flight).data());
}

std::string FitProblem::LiftSignName() const {
  std::string name;
  for (const FitFlight& f : flights_) {
    const std::string n = aerofit::LiftSignName(f.observations->scenario.coefficients.lift_sign);
    name = name.empty() || name == n ? n : "mixed";
  }
  return name;
}

}  // namespace aerofit
