#pragma once
// The exit codes of every geoloc command, one meaning each, so scripts and CI
// can tell bad input from a failed estimate. Listed in `geoloc --help` and
// the README; keep the three in step.
namespace geoloc::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;     // a defect in geoloc: please report it
inline constexpr int kExitBadInput = 2;     // a file, field or option is wrong (message says which)
inline constexpr int kExitEstimation = 3;   // ran, but estimation failed (outputs say why)
inline constexpr int kExitCheckFailed = 4;  // `geoloc check`: a bound failed
inline constexpr int kExitOutput = 5;       // an output could not be written (disk, permissions)
inline constexpr int kExitExpectation = 6;  // `run`/`estimate --expect`: an expectation failed
inline constexpr int kExitMissingPart = 7;  // geoloc_imaging.so missing or not this build's
inline constexpr int kExitInfeasible = 8;   // `scenario check`: the geometry cannot work
inline constexpr int kExitRankFailed = 9;  // a rank of an MPI study failed; resumable with --resume
inline constexpr int kExitInterrupted = 130;  // stopped by SIGINT/SIGTERM; resumable with --resume

inline constexpr const char* kExitCodesHelp =
    "Exit codes: 0 success; 1 internal error (a bug: please report it); 2 bad input (a file, "
    "field or option; the message names it); 3 estimation failed; 4 a `check` bound failed; "
    "5 an output could not be written; 6 an --expect expectation failed; 7 a part of geoloc is "
    "missing (the image module; the message names the path); 8 `scenario check`: the scenario "
    "cannot work (a warning says what to change); 9 a rank of an MPI study failed (the message "
    "names it and its runs; resume with --resume); 130 interrupted (resume with --resume).";

}  // namespace geoloc::app
