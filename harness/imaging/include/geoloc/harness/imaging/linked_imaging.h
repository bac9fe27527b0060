#pragma once
// The image module's harness entry points, implemented over
// RenderedObservationSource (geoloc_harness_imaging). The module
// (app/imaging_module_entry.cpp) returns this table; a program that links
// geoloc_harness_imaging directly may hand it to ProvideImagingModule.
#include "geoloc/harness/sources/imaging_module.h"

namespace geoloc::harness {

const ImagingModule& LinkedImagingModule();

}  // namespace geoloc::harness
