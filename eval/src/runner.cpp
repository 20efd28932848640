#include "vigil/eval/runner.hpp"

#include "vigil/detect/methods.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <ostream>

namespace vigil::eval {
namespace {

// The placement error of each alarm region that touches the smoke and has a ground point.
void add_placement_errors(const detect::FrameResult& result, const cv::Mat1b& near_smoke,
                          double source_distance_m, std::vector<double>& errors) {
  for (const auto& r : result.regions)
    if (r.alarm && r.ground_px && cv::countNonZero(near_smoke(r.bbox) & r.mask) > 0)
      errors.push_back(std::abs(r.ground_distance_m - source_distance_m) / source_distance_m);
}

// One row per region of a frame (RunOptions::region_trace). near_smoke: the dilated ground truth,
// empty where the frame has smoke but no mask (its on_smoke_px is left empty).
void write_region_rows(std::ostream& csv, std::size_t frame, double t_s,
                       const detect::FrameResult& result, const cv::Mat1b& near_smoke) {
  for (const auto& r : result.regions) {
    csv << frame << "," << t_s << "," << r.track_id << "," << r.bbox.x << "," << r.bbox.y << ","
        << r.bbox.width << "," << r.bbox.height << "," << r.pixel_count << ",";
    if (!near_smoke.empty()) csv << cv::countNonZero(near_smoke(r.bbox) & r.mask);
    csv << "," << int(r.alarm) << "," << detect::stage_names(r.stages_passed) << ","
        << r.area_min_m2 << "," << r.distance_median_m << "," << r.ground_distance_m << ","
        << r.foot_fri << "," << r.mean_fri << "," << r.score << "\n";
  }
}

// The frame's residual after the mast-shake compensation: true_shift_px, the frame's shake less
// the first frame's (the stabiliser aligns every frame with the first, detect/stabiliser.hpp),
// against the shift the detector took out.
void score_shake(cv::Point2d true_shift_px, cv::Point2d compensated_px, FrameOutcome& o,
                 ShakeOutcome& sequence) {
  o.shake_residual_px = cv::norm(true_shift_px - compensated_px);
  sequence.shaken = sequence.shaken || cv::norm(true_shift_px) > kShakeOffPx;
  ++sequence.frames;
  sequence.compensated_frames += compensated_px != cv::Point2d();
  sequence.frames_off += *o.shake_residual_px > kShakeOffPx;
  sequence.residual_sum_px += *o.shake_residual_px;
}

}  // namespace

RunOutcome run_evaluation(const std::vector<Dataset>& datasets, const std::string& method,
                          const std::string& variant, const DetectorFactory& make_detector,
                          const RunOptions& options) {
  const auto run_start = std::chrono::steady_clock::now();
  RunOutcome run;
  run.method = method;
  run.variant = variant;
  const cv::Mat kernel = cv::getStructuringElement(
      cv::MORPH_ELLIPSE,
      cv::Size(2 * options.truth_dilation_px + 1, 2 * options.truth_dilation_px + 1));
  // Sequences are independent (a detector each): scored in parallel, merged in order.
  std::vector<RunOutcome> parts(datasets.size());
  std::vector<std::exception_ptr> errors(datasets.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t index = 0; index < datasets.size(); ++index) {
    try {
      const Dataset& d = datasets[index];
      RunOutcome& part = parts[index];
      auto detector = make_detector(d);
      SequenceOutcome seq;
      seq.id = d.sequence_id;
      std::optional<std::filesystem::path> out_dir;
      std::ofstream csv, regions_csv;
      if (options.report_dir) {
        out_dir = *options.report_dir / (method + "-" + variant) / d.sequence_id;
        std::filesystem::create_directories(*out_dir / "masks");
        csv.open(*out_dir / "frames.csv");
        csv << "frame,file,t_s,gt_smoke,alarm,overlap,tp,fp,tn,fn,shake_residual_px\n";
        if (options.region_trace) {
          regions_csv.open(*out_dir / "regions.csv");
          regions_csv
              << "frame,t_s,track,x,y,width,height,pixels,on_smoke_px,alarm,stages,"
                 "area_min_m2,distance_median_m,ground_distance_m,foot_fri,mean_fri,score\n";
        }
      }
      for (std::size_t k = 0; k < d.frames.size(); ++k) {
        const FrameEntry& f = d.frames[k];
        const cv::Mat image = cv::imread(d.path_of(f.image).string(), cv::IMREAD_COLOR);
        if (image.empty())
          throw DatasetError(d.manifest_path().string() + ": frame '" + f.image +
                             "' cannot be decoded");
        cv::Mat1b truth(image.size(), 0);
        if (f.mask) {
          truth = cv::imread(d.path_of(*f.mask).string(), cv::IMREAD_GRAYSCALE);
          if (truth.size() != image.size())
            throw DatasetError(d.manifest_path().string() + ": mask '" + *f.mask +
                               "' differs in size from its frame");
        }
        const auto detector_start = std::chrono::steady_clock::now();
        const detect::FrameResult result = detector->process(image, f.t_s);
        part.detector_s +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - detector_start)
                .count();
        ++part.frames;
        const cv::Mat1b detection = detect::alarm_mask(result, image.size());
        FrameOutcome o;
        o.frame = k;
        o.t_s = f.t_s;
        o.gt_smoke = f.smoke;
        o.smoke_contrast = f.smoke_contrast;
        if (f.shake_px && d.frames.front().shake_px)
          score_shake(*f.shake_px - *d.frames.front().shake_px, result.compensated_shift_px, o,
                      seq.shake ? *seq.shake : seq.shake.emplace());
        o.alarm = cv::countNonZero(detection) > 0;
        const bool tracing = regions_csv.is_open();
        // The dilated truth, where the frame's truth is known (a mask, or no smoke) and read: to
        // score an alarm on the smoke, or for the trace.
        const bool truth_known = f.mask || !f.smoke;
        cv::Mat1b near_smoke;
        if (truth_known && (tracing || (f.smoke && o.alarm)))
          cv::dilate(truth >= 128, near_smoke, kernel);
        if (tracing) write_region_rows(regions_csv, k, f.t_s, result, near_smoke);
        if (f.smoke && o.alarm) {
          if (!f.mask) {
            o.overlap = true;  // no mask to place the smoke: any alarm counts
          } else {
            o.overlap = cv::countNonZero(near_smoke & detection) > 0;
            if (f.smoke_distance_m)
              add_placement_errors(result, near_smoke, *f.smoke_distance_m, seq.placement_errors);
          }
        }
        // Fuzzy counts with vectorised sums (equal to local_confusion(), tested): TP = sum mu over
        // detected pixels, FN = the rest of sum mu, FP = detected pixels less TP, TN = the rest.
        const double mu_all = cv::sum(truth)[0] / 255.0;
        const double mu_detected = cv::sum(truth & detection)[0] / 255.0;
        const double detected = cv::countNonZero(detection);
        o.local = {mu_detected, double(truth.total()) - mu_all - (detected - mu_detected),
                   detected - mu_detected, mu_all - mu_detected};
        // Global measures, the image as the unit (§6).
        if (f.smoke) {
          ++seq.smoke_frames;
          seq.detected_frames += o.overlap;
          if (!seq.source_distance_m) seq.source_distance_m = f.smoke_distance_m;
          (o.overlap ? part.global.tp : part.global.fn) += 1;
          if (o.alarm && !o.overlap) ++seq.misplaced_alarms;
        } else {
          (o.alarm ? part.global.fp : part.global.tn) += 1;
        }
        if (f.smoke && !seq.first_smoke_frame) seq.first_smoke_frame = k;
        if (o.overlap) {
          seq.detected = true;
          if (!seq.first_alarm_frame) seq.first_alarm_frame = k;
          if (f.smoke_distance_m)
            seq.farthest_detected_m =
                std::max(seq.farthest_detected_m.value_or(0.0), *f.smoke_distance_m);
        }
        seq.smoke = seq.smoke || f.smoke;
        const Measures local = measures_of(o.local);
        if (o.local.tp + o.local.fn > 0) part.local_cd.push_back(local.cd);
        part.local_fa.push_back(local.fa);
        part.local_mcc.push_back(local.mcc);
        if (out_dir) {
          char name[32];
          std::snprintf(name, sizeof name, "%06zu.png", k);
          // 1-bit PNG: the mask is 0/255, reads back as 0/255, and encodes ~10x faster.
          cv::imwrite((*out_dir / "masks" / name).string(), detection,
                      {cv::IMWRITE_PNG_BILEVEL, 1});
          csv << k << "," << f.image << "," << f.t_s << "," << int(f.smoke) << "," << int(o.alarm)
              << "," << int(o.overlap) << "," << o.local.tp << "," << o.local.fp << ","
              << o.local.tn << "," << o.local.fn << ",";
          if (o.shake_residual_px) csv << *o.shake_residual_px;
          csv << "\n";
        }
        seq.frames.push_back(o);
      }
      if (seq.first_smoke_frame && seq.first_alarm_frame)
        seq.time_to_detection_s =
            d.frames[*seq.first_alarm_frame].t_s - d.frames[*seq.first_smoke_frame].t_s;

      part.sequences.push_back(std::move(seq));
    } catch (...) {
      errors[index] = std::current_exception();
    }
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  for (auto& part : parts) {
    run.global.tp += part.global.tp;
    run.global.tn += part.global.tn;
    run.global.fp += part.global.fp;
    run.global.fn += part.global.fn;
    for (auto* v : {&run.local_cd, &run.local_fa, &run.local_mcc}) {
      const auto& from = v == &run.local_cd   ? part.local_cd
                         : v == &run.local_fa ? part.local_fa
                                              : part.local_mcc;
      v->insert(v->end(), from.begin(), from.end());
    }
    run.detector_s += part.detector_s;
    run.frames += part.frames;
    run.sequences.push_back(std::move(part.sequences.front()));
  }
  run.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
  return run;
}

}  // namespace vigil::eval
