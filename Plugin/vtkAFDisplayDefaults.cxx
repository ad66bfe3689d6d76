// The colour maps ParaView gives AngioFusion's arrays when it first colours by them, registered
// when the plugin loads: greyscale for the volumes' and the Angiogram Reader's "Intensity"
// (stored values, bright where they are high: bone in a CT, as the scanner shows it), and
// ParaView's "X Ray" preset for the phantom's angiograms, whose values are line integrals
// (attenuation): dark where they are high, vessels dark on a light field as on film.
//
// ParaView 5.11 looks up ".standard_presets.<array name>" in its settings when it makes an array's
// colour map (vtkSMTransferFunctionManager); it registers its own ("vtkBlockColors", ...) the same
// way, at priority 0. A user's own settings (Save as Default in the colour map editor) have a
// higher priority and win.
//
// Angiogram Fusion's and Over Projection's outputs are colour images (unsigned char RGB, and
// straight-alpha RGBA, their active scalars); they are shown
// with a representation of its own name (AFTrueColourImageRepresentation, ParaView's image
// representation) whose Map Scalars is off by default, so that it shows in its own colours rather
// than through a colour map of their magnitude. Its Slice type comes from the fusion's hints.
#include <vtkSMSettings.h>

namespace
{
struct DisplayDefaults
{
  DisplayDefaults()
  {
    vtkSMSettings::GetInstance()->AddCollectionFromString(
      R"({ "standard_presets": { "Intensity": "Grayscale", "Unsubtracted": "X Ray",
           "Subtracted": "X Ray", "Markers": "X Ray" },
         "representations": { "AFTrueColourImageRepresentation": { "MapScalars": 0 } } })",
      0.0);
  }
};
const DisplayDefaults Registered;
} // namespace
