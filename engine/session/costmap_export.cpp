#include "session/costmap_export.h"

#include <filesystem>
#include <memory>
#include <vector>

#include "common/pending_file.h"

#include "costmap/costmap_file.h"
#include "costmap/layered_costmap.h"
#include "costmap/static_layer.h"

namespace lidarmap::session {

costmap::Costmap2D costmapFromImage(const CostImage& image) {
  costmap::Costmap2D grid(image.width, image.height, image.resolution, image.origin_x,
                          image.origin_y);
  if (image.costs.size() == grid.cells().size())
    std::copy(image.costs.begin(), image.costs.end(), grid.data());
  return grid;
}

Status exportCostmapImages(const CostmapImages& images, const std::string& directory,
                           const ProgressCallback& progress) {
  static const char* const kNames[kCostLayerCount] = {"static", "obstacle", "inflation", "master"};
  constexpr double kEncoding = 0.4;  // the share of encoding in the reports
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) return Status::failure("cannot create " + directory + ": " + ec.message());
  // Every file in memory first, then written under temporary names, then renamed together.
  std::vector<costmap::EncodedFile> files;
  for (std::size_t k = 0; k < kCostLayerCount; ++k) {
    const std::shared_ptr<const CostImage>& image = images.layers[k];
    if (!image || image->width <= 0 || image->height <= 0) continue;
    if (image->costs.size() != static_cast<std::size_t>(image->width) * image->height)
      return Status::failure(std::string("the ") + kNames[k] + " layer's image is inconsistent");
    const costmap::Costmap2D grid = costmapFromImage(*image);
    const std::filesystem::path base = std::filesystem::path(directory) / kNames[k];
    auto raw = costmap::encodeCostmap(grid, base.string() + ".yaml");
    if (!raw) return Status::failure(raw.error());
    auto colour = costmap::encodeCostmapColour(grid, base.string() + ".png");
    if (!colour) return Status::failure(colour.error());
    for (costmap::EncodedFile& f : *raw) files.push_back(std::move(f));
    files.push_back(std::move(colour).value());
    if (!keepGoing(progress, kEncoding * static_cast<double>(k + 1) / kCostLayerCount))
      return cancelledStatus();
  }
  if (files.empty()) return Status::failure("there is no costmap to export yet");
  std::size_t total = 0, written = 0;
  for (const costmap::EncodedFile& f : files) total += f.bytes.size();
  std::vector<std::unique_ptr<PendingFile>> pending;
  for (const costmap::EncodedFile& f : files) {
    const double from = kEncoding + (1.0 - kEncoding) * static_cast<double>(written) / total;
    written += f.bytes.size();
    const double to = kEncoding + (1.0 - kEncoding) * static_cast<double>(written) / total;
    pending.push_back(std::make_unique<PendingFile>());
    if (Status s = pending.back()->write(f.path, f.bytes, progressPart(progress, from, to)); !s)
      return s;
    // Small files are written in one piece: ask after each as well.
    if (!keepGoing(progress, to)) return cancelledStatus();
  }
  // In file order: each layer's PGM before the YAML that names it.
  for (const std::unique_ptr<PendingFile>& f : pending)
    if (Status s = f->commit(); !s) return s;
  syncDirectory(directory);
  return Status::success();
}

Result<std::shared_ptr<const CostmapImages>> costmapForStaticMap(
    const costmap::CostmapParams& params, const io::OccupancyMap& map) {
  using R = Result<std::shared_ptr<const CostmapImages>>;
  if (Status s = costmap::validate(params); !s) return R::failure(s.error());
  std::unique_ptr<costmap::LayeredCostmap> costmap = costmap::buildLayeredCostmap(params);
  auto* layer = dynamic_cast<costmap::StaticLayer*>(costmap->layer("static"));
  if (!layer) return R::failure("the costmap has no static layer");
  if (Status s = layer->setMap(map); !s) return R::failure(s.error());
  const double cx = map.origin_x + map.width * map.resolution / 2.0;
  const double cy = map.origin_y + map.height * map.resolution / 2.0;
  costmap->updateMap(cx, cy, 0.0);
  auto images = std::make_shared<CostmapImages>();
  uint64_t revision = 0;
  const auto image =
      [&revision](const costmap::Costmap2D* grid) -> std::shared_ptr<const CostImage> {
    if (!grid) return nullptr;
    return std::make_shared<const CostImage>(CostImage::fromCostmap(*grid, ++revision));
  };
  images->layers[static_cast<std::size_t>(CostLayer::kStatic)] = image(layer->grid());
  if (const costmap::Layer* l = costmap->layer("obstacle"))
    images->layers[static_cast<std::size_t>(CostLayer::kObstacle)] = image(l->grid());
  if (const costmap::Layer* l = costmap->layer("inflation"))
    images->layers[static_cast<std::size_t>(CostLayer::kInflation)] = image(l->grid());
  images->layers[static_cast<std::size_t>(CostLayer::kMaster)] = image(&costmap->costmap());
  images->revision = 1;
  images->inflation_radius = params.inflation_layer.inflation_radius;
  images->cost_scaling_factor = params.inflation_layer.cost_scaling_factor;
  images->inscribed_radius = costmap->inscribedRadius();
  return R(std::shared_ptr<const CostmapImages>(std::move(images)));
}

}  // namespace lidarmap::session
