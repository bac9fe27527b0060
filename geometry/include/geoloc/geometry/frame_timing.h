#pragma once
// The timing of every sampled stream (camera frames, GPS/AHRS samples),
// written once: a stream at rate_hz over a flight of duration_s has samples
// k = 0 .. SampleCount - 1 at t_k = k / rate_hz, the last one at or before
// the end (within 1e-9 of a period, so a flight of exactly n periods has
// n + 1 samples whatever the rounding of duration_s * rate_hz).
// docs/conventions.md, "Time".

namespace geoloc::geometry {

// Samples in [0, duration_s] (duration_s >= 0, rate_hz > 0, checked by the
// callers' options); at least 1.
int SampleCount(double duration_s, double rate_hz);
// t_k, seconds.
double SampleTime(int k, double rate_hz);
// The sample nearest time_s among the `count` samples (count >= 1):
// round(time_s * rate_hz), a time halfway between two samples taking the
// later one, then clamped to [0, count - 1] so that a time before the start
// or after the last sample takes the first or the last sample.
int NearestSample(double time_s, double rate_hz, int count);

}  // namespace geoloc::geometry
