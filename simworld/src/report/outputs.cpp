// writeRunOutputs: the run folder's files.
#include "swarmnet/world/report.hpp"

#include "swarmnet/output_util.hpp"

#include <filesystem>
#include <sstream>

namespace swarmnet::world {

void writeRunOutputs(const std::string& dir, const RunReport& report, const SceneGeometry& scene,
                     const std::vector<TrajectorySample>& samples,
                     const std::vector<double>& snapshot_times) {
  namespace fs = std::filesystem;
  const fs::path root(dir.empty() ? "." : dir);
  ensureDirectory(root);
  const std::string title = report.scenario.empty() ? std::string("run") : report.scenario;
  writeFile(root / "report.json", reportJson(report, scene));
  {
    std::ostringstream csv;
    writeTrajectoriesCsv(csv, samples);
    writeFile(root / "trajectories.csv", csv.str());
  }
  const std::string trajectories = trajectorySvg(scene, samples, title + ": route and trajectories");
  writeFile(root / "trajectories.svg", trajectories);
  const std::string snapshots = snapshotsSvg(scene, samples, snapshot_times, title + ": snapshots");
  writeFile(root / "snapshots.svg", snapshots);
  writeFile(root / "report.html", reportHtml(report, scene, trajectories, snapshots));
}

} // namespace swarmnet::world
