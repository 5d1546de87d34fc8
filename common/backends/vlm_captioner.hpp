#pragma once
// Perception once per map node: a vision-language model describes the 24 views of a
// viewpoint (8 heading sectors of 45 degrees x looking down, level, up), and the answers are
// that viewpoint's entry in a captions file (observations/captions/<scan>.json).
//
// crops_per_request views go in one chat request (24 / crops_per_request requests per
// viewpoint). With several, the reply must be a JSON array of that many strings, one caption
// per image in the order sent (asked once more, then the viewpoint fails); with one, any
// non-empty answer is the caption, trimmed to its first line.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/domain/types.hpp"
#include "common/images/panorama_views.hpp"
#include "common/model_client/model_endpoint.hpp"
#include "common/model_client/panorama_images.hpp"

namespace travel {

struct CaptionOptions {
  int crops_per_request = 8;      // 1, 2, 3, 4, 6, 8, 12 or 24
  double heading_offset_deg = 0;  // the heading at the panorama's left edge (skybox: face 1's centre)
  images::ViewGeometry view;      // each crop: 60 degrees wide, 384 x 288 pixels
};

// One of the 24 views: sector 0-7 (heading 45 * sector to 45 * sector + 45), row 0 down,
// 1 middle (level), 2 top.
struct CaptionView {
  int sector = 0;
  int row = 0;
  images::ViewDirection direction() const;
  std::string describe() const;  // "heading 0 - 45, looking down"
};

// The views of each request of a viewpoint, in the order they are sent: row by row (the 8
// sectors looking down first), crops_per_request at a time. Throws travel::Error unless
// crops_per_request divides 24.
std::vector<std::vector<CaptionView>> caption_requests(int crops_per_request);

class VlmCaptioner {
 public:
  // Throws travel::Error when crops_per_request does not divide 24.
  VlmCaptioner(std::shared_ptr<const model::ModelEndpoint> endpoint, model::PanoramaImageOptions images,
               CaptionOptions options);

  int requests_per_viewpoint() const { return static_cast<int>(requests_.size()); }
  const model::CallCounters& counters() const { return endpoint_->counters(); }
  const model::ServerOptions& server() const { return endpoint_->options(); }
  const std::vector<CaptionView>& views_of_request(int index) const { return requests_.at(static_cast<size_t>(index)); }

  // The viewpoint's captions in the captions file's format ("heading 0 - 45:\ndown: ...").
  // Throws travel::Error naming a missing or undecodable image, model::ServerError, or
  // model::MalformedReply naming the viewpoint.
  std::string caption(const std::string& scan, const ViewpointId& viewpoint) const;

  static model::Conversation prompt(const std::vector<CaptionView>& views, std::vector<std::string> jpegs);
  // `count` captions from a reply: for count > 1 a JSON array of that many non-empty strings,
  // for 1 any non-empty text (its first non-empty line); nullopt otherwise. Captions are put on
  // one line, whitespace collapsed.
  static std::optional<std::vector<std::string>> parse_reply(const std::string& reply, size_t count);

 private:
  images::PanoramaSource panorama(const std::string& scan, const ViewpointId& viewpoint) const;

  std::shared_ptr<const model::ModelEndpoint> endpoint_;
  model::PanoramaImages images_;
  CaptionOptions options_;
  std::vector<std::vector<CaptionView>> requests_;
};

}  // namespace travel
