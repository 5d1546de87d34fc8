#include "common/net/mdp.hpp"

namespace travel::net::mdp {

std::string_view to_string(ClientCommand command) {
  switch (command) {
    case ClientCommand::kRequest: return "REQUEST";
    case ClientCommand::kReply: return "REPLY";
    case ClientCommand::kError: return "ERROR";
    case ClientCommand::kRequests: return "REQUESTS";
    case ClientCommand::kReplies: return "REPLIES";
    case ClientCommand::kHeartbeat: return "HEARTBEAT";
  }
  return "UNKNOWN";
}

std::string_view to_string(WorkerCommand command) {
  switch (command) {
    case WorkerCommand::kReady: return "READY";
    case WorkerCommand::kRequest: return "REQUEST";
    case WorkerCommand::kReply: return "REPLY";
    case WorkerCommand::kHeartbeat: return "HEARTBEAT";
    case WorkerCommand::kDisconnect: return "DISCONNECT";
    case WorkerCommand::kError: return "ERROR";
    case WorkerCommand::kRequests: return "REQUESTS";
    case WorkerCommand::kReplies: return "REPLIES";
  }
  return "UNKNOWN";
}

}  // namespace travel::net::mdp
