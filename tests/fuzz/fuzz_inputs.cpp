// libFuzzer targets for Camber's input readers (tools/fuzz.sh builds and runs them with
// AddressSanitizer, UndefinedBehaviorSanitizer and -fsanitize=float-cast-overflow).
// One source, one target per reader, chosen at compile time (CAMBER_FUZZ_TARGET):
//   model     JSON text -> buildModel          (a model file)
//   maneuver  JSON text -> parseManeuver        (a maneuver file)
//   tir       text      -> parseTirText         (a PAC2002 .tir file)
//   project   JSON text -> parseProject         (a project: model and maneuvers resolved
//                                                against the bundled files)
// A reader may refuse its input with InputError (bad input) or NumericalError; anything else
// that escapes (another exception type, a crash, undefined behaviour) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/core/errors.hpp"
#include "engine/io/json_reader.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "engine/project/project.hpp"
#include "engine/tires/tir_file.hpp"

#define CAMBER_STR2(x) #x
#define CAMBER_STR(x) CAMBER_STR2(x)

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string target = CAMBER_STR(CAMBER_FUZZ_TARGET);
  try {
    if (target == "tir") {
      (void)camber::parseTirText(text, "fuzz.tir");
    } else {
      const nlohmann::json doc = camber::JsonIn::parseText(text, "fuzz.json");
      if (target == "model") (void)camber::buildModel(doc, "fuzz.json");
      if (target == "maneuver") (void)camber::parseManeuver(doc, "fuzz.json", "");
      if (target == "project") (void)camber::parseProject(doc, std::string(CAMBER_SOURCE_DIR) + "/models/projects/fuzz.json");
    }
  } catch (const camber::InputError&) {
  } catch (const camber::NumericalError&) {
  }
  return 0;
}
