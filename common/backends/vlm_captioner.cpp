#include "common/backends/vlm_captioner.hpp"

#include <array>
#include <cctype>

#include "common/core/error.hpp"
#include "common/images/image_files.hpp"
#include "common/model_client/json_reply.hpp"
#include "common/model_client/model_errors.hpp"

namespace travel {

namespace {

constexpr int kSectors = 8, kRows = 3, kViews = kSectors * kRows;
constexpr std::array<const char*, kRows> kRowNames{"down", "middle", "top"};
constexpr std::array<double, kRows> kRowElevation{-30, 0, 30};  // R2R's three elevations
constexpr std::array<const char*, kRows> kRowLook{"looking down", "looking level", "looking up"};

constexpr const char* kSystemPrompt = "You describe photographs of places inside buildings, in one short sentence each.";
constexpr const char* kCorrection =
    "That was not a JSON array with one caption string per image. Answer with only the JSON array.";

// One line, whitespace runs as one space, no surrounding space.
std::string one_line(const std::string& text) {
  std::string out;
  for (const unsigned char c : text) {
    if (std::isspace(c)) {
      if (!out.empty() && out.back() != ' ') out += ' ';
    } else {
      out += static_cast<char>(c);
    }
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

}  // namespace

images::ViewDirection CaptionView::direction() const {
  return {45.0 * sector + 22.5, kRowElevation[static_cast<size_t>(row)]};
}

std::string CaptionView::describe() const {
  return "heading " + std::to_string(45 * sector) + " - " + std::to_string(45 * sector + 45) + ", " +
         kRowLook[static_cast<size_t>(row)];
}

VlmCaptioner::VlmCaptioner(std::shared_ptr<const model::ModelEndpoint> endpoint, model::PanoramaImageOptions images,
                           CaptionOptions options)
    : endpoint_(std::move(endpoint)),
      images_([&] {
        images.skybox_faces = {0, 1, 2, 3, 4, 5};  // every face: views reach above and below the side faces
        return model::PanoramaImages(std::move(images));
      }()),
      options_(options),
      requests_(caption_requests(options.crops_per_request)) {}

std::vector<std::vector<CaptionView>> caption_requests(int crops_per_request) {
  if (crops_per_request < 1 || kViews % crops_per_request != 0)
    throw Error("crops_per_request must divide 24 (1, 2, 3, 4, 6, 8, 12 or 24), not " + std::to_string(crops_per_request));
  std::vector<std::vector<CaptionView>> requests(static_cast<size_t>(kViews / crops_per_request));
  for (int i = 0; i < kViews; ++i)
    requests[static_cast<size_t>(i / crops_per_request)].push_back({i % kSectors, i / kSectors});
  return requests;
}

images::PanoramaSource VlmCaptioner::panorama(const std::string& scan, const ViewpointId& viewpoint) const {
  std::vector<cv::Mat> decoded = images_.images(scan, viewpoint);  // all six faces for a skybox
  try {
    if (images_.options().layout == model::ImageLayout::kEquirectangular)
      return images::PanoramaSource::equirectangular(std::move(decoded.front()), options_.heading_offset_deg);
    return images::PanoramaSource::skybox(std::move(decoded), options_.heading_offset_deg);
  } catch (const Error& e) {
    throw Error("panorama of viewpoint " + viewpoint + " in scan " + scan + ": " + e.what());
  }
}

model::Conversation VlmCaptioner::prompt(const std::vector<CaptionView>& views, std::vector<std::string> jpegs) {
  std::string task;
  if (views.size() == 1) {
    task = "The image is a view from one place in a building (" + views.front().describe() +
           "). Describe what it shows in one short sentence, such as \"a kitchen with a white counter and a sink\".";
  } else {
    task = "The " + std::to_string(views.size()) + " images are views from one place in a building:\n";
    for (size_t i = 0; i < views.size(); ++i) task += std::to_string(i + 1) + ". " + views[i].describe() + "\n";
    task += "Describe what each image shows in one short sentence, such as \"a kitchen with a white counter and a "
            "sink\". Answer with only a JSON array of " + std::to_string(views.size()) +
            " strings, one caption per image in this order.";
  }
  model::ChatMessage user{"user", {}};
  for (auto& jpeg : jpegs) user.content.push_back(model::ContentPart::jpeg(std::move(jpeg)));
  user.content.push_back(model::ContentPart::text(task));
  return {{"system", {model::ContentPart::text(kSystemPrompt)}}, std::move(user)};
}

std::optional<std::vector<std::string>> VlmCaptioner::parse_reply(const std::string& reply, size_t count) {
  std::vector<std::string> captions;
  if (count == 1) {
    size_t start = 0;
    for (size_t end; start <= reply.size(); start = end + 1) {
      end = std::min(reply.find('\n', start), reply.size());
      std::string line = one_line(reply.substr(start, end - start));
      if (!line.empty()) return std::vector<std::string>{std::move(line)};
    }
    return std::nullopt;
  }
  const auto value = model::parse_json_reply(reply);
  if (!value || !value->is_array() || value->size() != count) return std::nullopt;
  for (const auto& item : *value) {
    if (!item.is_string()) return std::nullopt;
    std::string caption = one_line(item.get<std::string>());
    if (caption.empty()) return std::nullopt;
    captions.push_back(std::move(caption));
  }
  return captions;
}

std::string VlmCaptioner::caption(const std::string& scan, const ViewpointId& viewpoint) const {
  const images::PanoramaSource source = panorama(scan, viewpoint);
  std::array<std::string, kViews> captions;  // by row * 8 + sector
  const int quality = images_.options().jpeg_quality;
  for (int r = 0; r < requests_per_viewpoint(); ++r) {
    const std::vector<CaptionView>& views = views_of_request(r);
    std::vector<std::string> jpegs;
    for (const auto& view : views) jpegs.push_back(images::encode_jpeg(source.render(view.direction(), options_.view), quality));
    const auto accept = [&](const std::string& reply) { return parse_reply(reply, views.size()).has_value(); };
    std::string problem;
    const auto reply = endpoint_->ask(prompt(views, std::move(jpegs)), accept, kCorrection, problem);
    if (!reply)
      throw model::MalformedReply("captioning viewpoint " + viewpoint + " in scan " + scan + " (request " +
                                  std::to_string(r + 1) + " of " + std::to_string(requests_per_viewpoint()) +
                                  "): two malformed replies, the last " + problem);
    const auto parsed = *parse_reply(*reply, views.size());
    for (size_t i = 0; i < views.size(); ++i)
      captions[static_cast<size_t>(views[i].row * kSectors + views[i].sector)] = parsed[i];
  }
  std::string text;
  for (int sector = 0; sector < kSectors; ++sector) {
    text += "heading " + std::to_string(45 * sector) + " - " + std::to_string(45 * sector + 45) + ":\n";
    for (int row = 0; row < kRows; ++row)
      text += std::string(kRowNames[static_cast<size_t>(row)]) + ": " + captions[static_cast<size_t>(row * kSectors + sector)] + "\n";
  }
  return text;
}

}  // namespace travel
