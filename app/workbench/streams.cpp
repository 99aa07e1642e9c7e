#include "app/workbench/streams.h"

#include "core/io/recording.h"

namespace tof::workbench {

std::vector<StreamEntry> StreamRegistry::forRig(int colourCameras) {
  std::vector<StreamEntry> e = {{{Stream::Depth}, "depth", tr("Depth")},
                                {{Stream::Amplitude}, "amplitude", tr("Amplitude")},
                                {{Stream::Confidence}, "confidence", tr("Confidence")}};
  for (int c = 0; c < colourCameras; ++c)
    // Numbered from 0, as the frame list ("colour 0: ... from ToF"), --stream and the recording's folders are.
    e.push_back({{Stream::Colour, c}, QString("colour%1").arg(c), colourCameras == 1 ? tr("Colour") : tr("Colour (camera %1)").arg(c)});
  e.push_back({{Stream::RegisteredColour}, "registered", tr("Colour on depth grid")});
  e.push_back({{Stream::GroundTruth}, "ground-truth", tr("Ground truth")});
  e.push_back({{Stream::PreprocessedDepth}, "preprocessed", tr("Preprocessed depth")});
  e.push_back({{Stream::Uncertainty}, "uncertainty", tr("Forest uncertainty")});
  e.push_back({{Stream::ClassProbability}, "probability", tr("Forest: probability of the chosen class")});
  e.push_back({{Stream::Margin}, "margin", tr("Forest margin")});
  return e;
}

std::optional<StreamChoice> StreamRegistry::parse(const QString& name) {
  if (name.startsWith("colour")) {
    bool ok = false;
    const int c = name.mid(6).toInt(&ok);
    if (ok && c >= 0 && c < 16) return StreamChoice{Stream::Colour, c};
    return std::nullopt;
  }
  for (const StreamEntry& e : forRig(0))
    if (e.cliName == name) return e.choice;
  return std::nullopt;
}

QString StreamRegistry::cliNames() {
  QStringList names;
  for (const StreamEntry& e : forRig(2)) names << e.cliName;
  return names.join(", ");
}

QString StreamRegistry::whyMissing(const StreamChoice& choice, const io::RecordingInfo& info, int colourCameras) {
  switch (choice.kind) {
    case Stream::Amplitude: return info.hasAmplitude ? QString() : tr("This recording has no amplitude (IR) images");
    case Stream::Confidence: return info.hasConfidence ? QString() : tr("This recording has no confidence images");
    case Stream::Colour: return choice.camera < colourCameras ? QString() : tr("This recording has no colour camera %1").arg(choice.camera);
    case Stream::RegisteredColour: return colourCameras > 0 ? QString() : tr("This recording has no colour camera");
    case Stream::GroundTruth: return info.hasGroundTruth ? QString() : tr("This recording has no ground-truth labels");
    default: return {};
  }
}

}  // namespace tof::workbench
