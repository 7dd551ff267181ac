// The nuisance polish of a pooled fit (phase 2b of FitObservations, fit.h):
// each flight's free launch nuisances refitted alone at the shared values
// (coefficients, cameras), from several starts, the best kept where it
// lowers that flight's chi-square; then the pooled solve again, until a
// round gains nothing.
//
// Why: in a pooled fit the solver moves every flight's nuisances and the
// shared coefficients together. With a spin free within its prior (three
// nuisances per flight, spin_prior_residual.h) a flight's spin axis has
// more than one local minimum, and the pooled solve stops where its path
// happened to end: two fits of the same model from different coefficient
// starts ended 2 500 chi-square apart on 60 SpinDOE flights (REAL_DATA.md),
// more than any law was worth. Fits that rank laws must reach, flight by
// flight, the best nuisances each law allows.
//
// The starts of a flight: its nuisances where the pooled solve left them;
// its launch as given (the importer's measured values); and, with a
// spin_prior, the pooled nuisances with the spin set to the measured
// vector and to that vector turned by 90 degrees (four ways) and by 180:
// the SpinDOE flights whose data disagree with their measured axis come to
// rest 50-125 degrees from it, in minima that depend on the path. A flight-alone fit sees only that
// flight's residual blocks, so a round costs about one pooled iteration per start; the flights run
// on the fit's threads.
#ifndef AEROFIT_FIT_NUISANCE_POLISH_H_
#define AEROFIT_FIT_NUISANCE_POLISH_H_

#include <string>
#include <vector>

#include "aerofit/fit/fit.h"

namespace aerofit {

class FitProblem;

// PolishStart and PolishRound are in fit.h (FitResult::polish).
// "pooled", "given", "measured_spin", "turned_spin"
const char* PolishStartName(PolishStart s);

// At most this many rounds of polish and pooled solve.
constexpr int kMaxPolishRounds = 5;
// A round that lowers the pooled chi-square by less than this ends the
// polish (the scale of NegligibleProgressCallback's steps).
constexpr double kPolishChi2Tolerance = 0.1;

// One round: refits every flight's free launch nuisances alone at the
// problem's current shared values, from each start, and writes the best
// into the problem's launch blocks where it lowers the flight's
// chi-square. Does not re-solve. `threads`: 0 for every core.
PolishRound PolishNuisances(FitProblem* problem, const FitSettings& settings, int threads);

}  // namespace aerofit

#endif  // AEROFIT_FIT_NUISANCE_POLISH_H_
