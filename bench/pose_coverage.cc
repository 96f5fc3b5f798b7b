// pose_coverage: how close the training poses come to a test trial's poses,
// as the tracker's error floor (docs/design.md: Subjects).
//
//   pose_coverage DATA_DIR TRAIN_ASF TRAIN_AMC[,TRAIN_AMC...] TEST_ASF TEST_AMC [FPS]
//
// Every frame of the test trial (subsampled to FPS, default 30) is matched to
// the training frame nearest it in MPJPE (bone tips, pelvis at the origin,
// heading frame: what `eval motions` scores). Printed: the mean and the
// quartiles of that nearest distance, in mm, with the training skeleton's
// bones (what the tracker outputs by default), with the test body's bone
// lengths (`track --skeleton`), after Procrustes, with the training angles on
// the test body's whole skeleton, and with the best turn about the vertical
// per frame; then each joint's share on the test body's bones. A tracker
// that found the best training pose in every frame would score about the
// first figure (`eval motions`' floor column); interpolation between training
// poses can do a little better, a wrong gait phase much worse.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/eval/metrics.h"
#include "core/eval/tracking_eval.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/features.h"
#include "core/mocap/skeleton.h"

namespace {

using namespace hgpt;

std::vector<std::string> SplitCommas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
}

std::vector<Eigen::Matrix3Xd> Tips(const Skeleton& skeleton, const Motion& motion) {
  const FeatureSet f = ExtractFeatures(motion);
  std::vector<Eigen::Matrix3Xd> out;
  for (int i = 0; i < f.y_all.rows(); ++i) out.push_back(JointTipsRelativeToPelvis(skeleton, f, f.y_all.row(i).transpose()));
  return out;
}

void Report(const char* what, std::vector<double> d) {
  std::sort(d.begin(), d.end());
  double mean = 0.0;
  for (double v : d) mean += v / static_cast<double>(d.size());
  const auto q = [&](double p) { return d[static_cast<size_t>(p * static_cast<double>(d.size() - 1))]; };
  std::printf("%-34s mean %6.1f  q25 %6.1f  median %6.1f  q75 %6.1f  max %6.1f mm (%zu frames)\n", what, 1000 * mean,
              1000 * q(0.25), 1000 * q(0.5), 1000 * q(0.75), 1000 * d.back(), d.size());
}

}  // namespace

int main(int argc, char** argv) {
  const bool help = argc == 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h");
  if (help || argc < 6 || argc > 7) {
    std::fprintf(help ? stdout : stderr,
                 "usage: %s DATA_DIR TRAIN_ASF TRAIN_AMC[,TRAIN_AMC...] TEST_ASF TEST_AMC [FPS]\n"
                 "  paths are relative to DATA_DIR/mocap/cmu; prints the nearest-training-pose MPJPE of every test frame\n",
                 argv[0]);
    return help ? 0 : 2;
  }
  try {
    const std::string dir = std::string(argv[1]) + "/mocap/cmu/";
    const double fps = argc == 7 ? std::stod(argv[6]) : 30.0;
    const Skeleton train_sk = ReadAsf(dir + argv[2]);
    const Skeleton test_sk = ReadAsf(dir + argv[4]);
    const Motion test = Subsample(ReadAmc(dir + argv[5], test_sk), fps);
    const std::vector<Eigen::Matrix3Xd> truth = Tips(test_sk, test);
    // Training poses on the training bones, and the same angles on the test body's bones.
    const Skeleton on_test_bones = WithBoneLengthsOf(train_sk, test_sk, argv[4]);
    std::vector<Eigen::Matrix3Xd> train_tips, train_tips_test_bones, train_tips_test_skeleton;
    for (const std::string& amc : SplitCommas(argv[3])) {
      const Motion m = Subsample(ReadAmc(dir + amc, train_sk), fps);
      for (auto& t : Tips(train_sk, m)) train_tips.push_back(t);
      Motion m2 = m;
      m2.skeleton = on_test_bones;
      for (auto& t : Tips(on_test_bones, m2)) train_tips_test_bones.push_back(t);
      Motion m3 = m;
      m3.skeleton = test_sk;
      for (auto& t : Tips(test_sk, m3)) train_tips_test_skeleton.push_back(t);
    }
    std::vector<double> nn, nn_bones, nn_pa, nn_yaw, best_yaws, nn_skel;
    Eigen::VectorXd per_joint = Eigen::VectorXd::Zero(truth.empty() ? 0 : truth.front().cols());
    for (const Eigen::Matrix3Xd& t : truth) {
      double best = std::numeric_limits<double>::infinity(), best_b = best, best_pa = best;
      size_t best_k = 0;
      double best_s = best;
      for (size_t k = 0; k < train_tips.size(); ++k) {
        best = std::min(best, MeanPointErrorM(train_tips[k], t));
        const double b = MeanPointErrorM(train_tips_test_bones[k], t);
        if (b < best_b) best_b = b, best_k = k;
        best_s = std::min(best_s, MeanPointErrorM(train_tips_test_skeleton[k], t));
        best_pa = std::min(best_pa, ProcrustesPointErrorM(train_tips[k], t));
      }
      // The same with the test pose turned about the vertical (CMU's +Y)
      // by the best of -30..30 degrees: a heading convention that differs
      // between the two skeletons' root axes shows here.
      double best_y = std::numeric_limits<double>::infinity(), yaw_at = 0.0;
      for (int deg = -30; deg <= 30; deg += 2) {
        const double a = deg * 3.14159265358979 / 180.0;
        const Eigen::Matrix3d r = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
        const Eigen::Matrix3Xd turned = r * t;
        for (size_t k = 0; k < train_tips.size(); ++k) {
          const double e = MeanPointErrorM(train_tips_test_bones[k], turned);
          if (e < best_y) best_y = e, yaw_at = deg;
        }
      }
      nn_yaw.push_back(best_y);
      best_yaws.push_back(yaw_at);
      nn.push_back(best);
      nn_bones.push_back(best_b);
      nn_skel.push_back(best_s);
      per_joint += (train_tips_test_bones[best_k] - t).colwise().norm().transpose() / static_cast<double>(truth.size());
      nn_pa.push_back(best_pa);
    }
    std::printf("%zu training poses, test %s\n", train_tips.size(), argv[5]);
    Report("nearest pose, training bones", nn);
    Report("nearest pose, test body's bones", nn_bones);
    Report("nearest pose after Procrustes", nn_pa);
    Report("on the test body's whole skeleton", nn_skel);
    Report("test bones, best yaw per frame", nn_yaw);
    std::printf("joints of the nearest pose (test bones), mean error in mm:");
    for (int j = 0; j < per_joint.size(); ++j) std::printf(" %s %.0f", test_sk.joint(j).name.c_str(), 1000 * per_joint[j]);
    std::printf("\n");
    double mean_yaw = 0.0;
    for (double y : best_yaws) mean_yaw += y / static_cast<double>(best_yaws.size());
    std::printf("mean best yaw %.1f deg\n", mean_yaw);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pose_coverage: %s\n", e.what());
    return 1;
  }
}
