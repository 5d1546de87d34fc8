#include "common/model_client/server_options.hpp"

#include <cstdlib>

namespace travel::model {

ServerOptions read_server_options(OptionReader& reader) {
  ServerOptions o;
  o.base_url = reader.require<std::string>("base_url");
  while (!o.base_url.empty() && o.base_url.back() == '/') o.base_url.pop_back();
  o.model = reader.require<std::string>("model");
  o.api_key_env = reader.get<std::string>("api_key_env", o.api_key_env);
  o.temperature = reader.get<double>("temperature", o.temperature);
  o.max_tokens = reader.get<int>("max_tokens", o.max_tokens);
  o.timeout_s = reader.get<double>("timeout_s", o.timeout_s);
  o.max_concurrency = reader.get<int>("max_concurrency", o.max_concurrency);
  o.keep_alive = reader.get<bool>("keep_alive", o.keep_alive);
  if (const YAML::Node pricing = reader.section("pricing"); pricing && !pricing.IsNull()) {
    OptionReader prices(pricing, reader.where("pricing"), "pricing");
    o.input_per_mtok = prices.get<double>("input_per_mtok", 0.0);
    o.output_per_mtok = prices.get<double>("output_per_mtok", 0.0);
    prices.reject_unknown();
    if (o.input_per_mtok < 0 || o.output_per_mtok < 0) throw Error(reader.where("pricing") + " must not be negative");
  }
  o.modality = reader.get<std::string>("modality", o.modality);
  o.retry.retries = reader.get<int>("retries", o.retry.retries);
  o.retry.backoff_initial_ms = reader.get<int>("backoff_initial_ms", o.retry.backoff_initial_ms);
  o.retry.backoff_max_ms = reader.get<int>("backoff_max_ms", o.retry.backoff_max_ms);
  o.retry.retry_after_max_ms = static_cast<int>(1000 * reader.get<double>("retry_after_max_s", o.retry.retry_after_max_ms / 1000.0));
  o.retry.unreachable_timeout_ms =
      static_cast<int>(1000 * reader.get<double>("unreachable_timeout_s", o.retry.unreachable_timeout_ms / 1000.0));
  if (o.retry.unreachable_timeout_ms < 0) throw Error(reader.where("unreachable_timeout_s") + " must not be negative");
  if (o.max_tokens < 1) throw Error(reader.where("max_tokens") + " must be at least 1");
  if (o.timeout_s <= 0) throw Error(reader.where("timeout_s") + " must be positive");
  if (o.max_concurrency < 1) throw Error(reader.where("max_concurrency") + " must be at least 1");
  if (o.retry.retries < 0) throw Error(reader.where("retries") + " must not be negative");
  if (o.retry.backoff_initial_ms < 0 || o.retry.backoff_max_ms < o.retry.backoff_initial_ms)
    throw Error(reader.where("backoff_max_ms") + " must be at least backoff_initial_ms (both non-negative)");
  return o;
}

std::string api_key(const ServerOptions& options) {
  if (options.api_key_env.empty()) return {};
  const char* value = std::getenv(options.api_key_env.c_str());
  if (!value || !*value)
    throw Error("the model server's API key variable " + options.api_key_env + " (api_key_env) is not set");
  return value;
}

}  // namespace travel::model
