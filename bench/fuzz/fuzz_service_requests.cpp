// The stage services' request handlers (common/services/stage_handlers.cpp) and the evaluator
// (common/services/evaluator.cpp) on the demo world with the embedded backends of
// configs/local.yaml: protobuf bodies as a worker receives them from the broker, decoded and
// acted on. The first byte picks the service (kServices below), the rest is the body; for the
// evaluator the rest is a sequence of messages (split_pieces) sent to one fresh evaluator, whose
// reports go to a scratch directory ($TRAVEL_FUZZ_SCRATCH, else /tmp). Bad input: net::ServiceError.
#include <unistd.h>

#include <filesystem>
#include <memory>

#include "bench/fuzz/harness_support.hpp"
#include "common/config/config.hpp"
#include "common/net/service_error.hpp"
#include "common/services/evaluator.hpp"
#include "common/services/stage_handlers.hpp"
#include "common/backends/backend_factory.hpp"
#include "travel/v1/run.pb.h"
#include "common/pipeline/prepare_method.hpp"

namespace {

using namespace travel;

struct Services {
  Config config;
  std::unique_ptr<World> world;
  BackendSet backends;
  MethodOptions method;
  std::filesystem::path scratch;
  std::vector<net::RequestHandler> handlers;
};

Services* state = nullptr;

void evaluate(std::string_view input) {
  services::Evaluator evaluator(*state->world, state->method, state->scratch / "journals");
  for (auto piece : fuzz::split_pieces(input)) {
    v1::EvaluatorMessage message;
    // Reports may only go to the scratch directory, whatever out_dir the input names.
    if (message.ParseFromArray(piece.data(), static_cast<int>(piece.size())) && message.has_open_run()) {
      message.mutable_open_run()->set_out_dir((state->scratch / "report").string());
      const std::string sandboxed = message.SerializeAsString();
      (void)evaluator.handle(sandboxed);
      continue;
    }
    (void)evaluator.handle(piece);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::quiet_logs();
  state = new Services;
  state->config = load_config(resolve_project_file("configs/local.yaml"));
  state->config.data_root = fuzz::demo_world();
  state->world = std::make_unique<World>(DataRoot(state->config.data_root), MapKind::kConnectivity);
  state->backends = make_backends(state->config, {.landmarks = true, .retrieval = true, .grounding = true, .rating = false});
  state->method = state->config.method;
  prepare_method(state->method, state->world->data_root(), {});
  // run.sh names a directory it removes afterwards; each process (-fork=N starts many) has its own.
  const char* scratch = std::getenv("TRAVEL_FUZZ_SCRATCH");
  state->scratch = std::filesystem::path(scratch && *scratch ? scratch : "/tmp") / ("travel-fuzz-" + std::to_string(getpid()));
  std::filesystem::create_directories(state->scratch);
  const World& world = *state->world;
  state->handlers = {
      services::landmarks_handler(*state->backends.landmarks),
      services::retrieval_handler(world, *state->backends.retriever, *state->backends.rooms,
                                  state->backends.pointer.get()),
      services::paths_handler(world, state->method),
      services::grounding_handler(world, *state->backends.grounder),
      services::alignment_handler(state->method),
  };
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const auto body = fuzz::bytes(data + 1, size - 1);
  const size_t pick = data[0] % (state->handlers.size() + 1);
  try {
    if (pick == state->handlers.size())
      evaluate(body);
    else
      (void)state->handlers[pick](body);
  } catch (const net::ServiceError&) {
  }
  return 0;
}
