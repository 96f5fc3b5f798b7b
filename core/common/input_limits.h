#pragma once
// The largest inputs HGPTrack reads (docs/formats.md: Size limits). A file,
// video or model past one of these is refused with an InputError naming the
// file, the place and the limit, before anything of its size is allocated,
// so a damaged or hostile file gives a one-line error instead of exhausting
// memory. Each limit is far above any real input; the reason is given with
// it. Raising one is a one-line change here (and in docs/formats.md).

#include <cstdint>
#include <istream>
#include <string>

namespace hgpt {

// Text files read whole into memory: ASF, AMC, BVH (core/mocap) and points
// JSON / CSV (vision/io). 256 MiB is ~600 times the largest CMU trial here
// (07_05.amc, 0.4 MB for 500 frames at 120 fps), i.e. hours of capture.
inline constexpr int64_t kMaxTextInputBytes = int64_t{256} << 20;

// Frames of one motion (AMC, BVH): 1,000,000 frames is 2.3 hours at
// 120 frames/s; CMU trials have at most tens of thousands.
inline constexpr int64_t kMaxMotionFrames = 1'000'000;

// Values of one motion, frames x channels (8 bytes each: 800 MB). The CMU
// skeleton has 62 channels, so this caps no real file before
// kMaxMotionFrames does; it stops a skeleton with absurdly many channels.
inline constexpr int64_t kMaxMotionValues = 100'000'000;

// Frames of one points file (JSON or CSV): 1,000,000 frames is 9 hours at
// 30 frames/s; each costs about 200 bytes once read (200 MB).
inline constexpr int64_t kMaxPointsFrames = 1'000'000;

// Model files (core/gp/model_archive.h) are read whole into memory. A model
// set on a 5-degree view sphere and one walk is 51 MB (docs/formats.md:
// Model set file); 4 GiB leaves room for 80 such walks.
inline constexpr int64_t kMaxModelFileBytes = int64_t{4} << 30;

// Rows and columns of one model block: the record readers turn them into
// int and Eigen::Index, so a block dimension above INT32_MAX cannot be a
// model this build made.
inline constexpr uint64_t kMaxModelBlockDimension = 0x7fffffff;

// Views of one view grid (ViewGridOptions; a model set's grid): a 1-degree
// sphere has 360 x 181 = 65,160; more than 1,048,576 is no sphere anyone
// trains, and the count must fit an int.
inline constexpr int64_t kMaxViewGridViews = int64_t{1} << 20;

// Video frames and images (vision/video_source.h): each side at most
// 16384 px and at most 2^27 px in all (134 Mpx, 400 MB as BGR; 8K video is
// 33 Mpx). A stream stating a larger size is refused when it is opened, a
// larger decoded frame or image when it is read.
inline constexpr int64_t kMaxFrameSidePx = 16384;
inline constexpr int64_t kMaxFramePixels = int64_t{1} << 27;

// Reads all of `in` (opened on `path`). Refuses, with an InputError naming
// `path`, the size and the limit, a file of more than `max_bytes`: from its
// size before reading anything when the stream can seek, else once that
// many bytes came. `what` names the kind of file ("AMC file"). Also an
// InputError when reading fails.
std::string ReadStreamWithLimit(std::istream& in, const std::string& path, int64_t max_bytes,
                                const std::string& what);

// The message tail that names a limit: "the limit for <what> is <limit>
// <unit> (docs/formats.md: Size limits)".
std::string LimitText(const std::string& what, int64_t limit, const std::string& unit);

}  // namespace hgpt
