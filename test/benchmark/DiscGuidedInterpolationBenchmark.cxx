// DiscGuidedInterpolationBenchmark: accuracy, wall time and peak memory of the interpolation
// methods on phantoms and real label maps, in one table.
//
//   DiscGuidedInterpolationBenchmark --sizes 160 --ks 4,8 --tsv bench.tsv
//   DiscGuidedInterpolationBenchmark --phantoms none --maps /work/shared/data --ks 2,4,8
//   DiscGuidedInterpolationBenchmark --quick        (smoke run: 64^3, k = 4, two phantoms)
//
// Cases: the phantoms of --phantoms at each of --sizes (1 mm voxels), then the label maps of
// --maps. For each case, each k of --ks and each method of --methods the truth is sparsified
// as DiscGuidedInterpolationEvaluate does it (dgi::tools::Sparsify): every k-th slice along
// --axis is kept, from the first labelled slice on, and every kept slice of their span is
// passed to the filter as an annotated slice, so that an empty kept slice caps the objects
// there. The result is compared with the truth in the slab between the first and the last kept
// slice (dgi::evaluation::Compare, on a crop of the slab around the two masks that gives the
// same numbers as the whole slab).
//
// Columns:
//   case         phantom/size, or the map's file name without its extension
//   k            every k-th slice kept
//   method       shape, centroid, disc-1999, disc, disc-aligned
//   label        "all": the union of the labels. For a map with several labels also "mean": the
//                mean over the labels of their Dice, HD95 and volume error (inf if any label
//                is inf); with --per-label also one row per label
//   kept         kept slices holding the label ("all": those holding any label; "mean": -)
//   dice, hd95_mm, vol_err_pct   Dice, 95% Hausdorff distance (mm), volume error (%)
//   components   face-connected components, truth->result
//   seconds      wall time of the filter's Update() alone (not reading, writing or measuring):
//                the median over the interpolation's runs (see --runs below)
//   peak_mib     peak resident set size of this interpolation's own process (see below); the
//                largest over its runs
//   error        why a run failed or a k was skipped (the table shows it only when a row has one)
//
// peak_mib is the child process's peak RSS (ru_maxrss, collected with wait4) including the
// input: each interpolation runs in a forked child that reads the sparse map from a temporary
// uncompressed NRRD, runs the filter, writes the result to another temporary NRRD with its time,
// and exits; the benchmark then reads the result and computes the measures. The peak thus
// includes the input and output images (32-bit int labels, the pixel type of the evaluate
// tool), the filter's working memory and the process's baseline (code and libraries; the
// "baseline" line printed on stderr at start-up is the peak of a child that does nothing).
// Nothing is subtracted. The children are forked by a small helper process that the benchmark
// forks at start-up, before it holds any image, not by the benchmark itself: the pages a forked
// child shares with its parent count in its RSS, so a child of the benchmark would count the
// truth and the other images the benchmark holds; and a child forked after ITK has started its
// thread pool would have no threads behind it.
//
// Timings are wall clock: on a machine shared with other work they are noisy. A run of a few
// tens of milliseconds can take half as long again in one child as in the next, which makes the
// ratio of two methods' single runs a coin toss on small maps. So an interpolation is run again,
// each time in a fresh child (cold, as a user's first run is), while its runs so far took less
// than --run-budget seconds in all, up to --runs runs, and `seconds` is the median of their
// times (of an even count, the mean of the middle two). A run of a second or more runs once.
// The methods of a case and k take turns, one run each per round, so that a slow spell of the
// machine falls on all of them rather than on one.
// The accuracy columns come from the last run; the filter is deterministic (DeterminismGTest),
// and a rerun whose result differs from the first run's by a voxel fails the row.
//
// For label maps, labels with fewer than --min-voxels voxels (default 500; stray voxels, such
// as labels 16-29 of the frog map) are removed from the truth first, with a note on stderr.
//
// Exit status: 0 when every run succeeded (a k skipped because fewer than two kept slices hold
// a label is not a failure); 2 when a run or a case failed (its row says why; the others are
// still run); 1 on bad options or input (one line on stderr, nothing run).
#include "dgiEvaluation.h"
#include "dgiCommandLine.h"
#include "dgiImageIO.h"
#include "dgiInterpolationRequest.h"
#include "dgiPhantoms.h"
#include "dgiTestFiles.h"
#include "dgiToolSupport.h"
#include "itkDiscGuidedInterpolationImageFilter.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkMultiThreaderBase.h"

#include <tclap/CmdLine.h>

#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace
{
const char * const ToolName = "DiscGuidedInterpolationBenchmark";

using ImageType = dgi::tools::LabelImage;
using FilterType = itk::DiscGuidedInterpolationImageFilter<ImageType>;
using MethodEnum = FilterType::MethodEnum;
using RegionType = ImageType::RegionType;
using dgi::tools::Fixed;
using dgi::tools::Join;
using dgi::tools::SplitList;

const char * const DefaultPhantoms = "sphere,ellipsoid,torus-lying,torus-standing,y-branch,two-bodies,"
                                     "two-bodies-two-labels,thin-tilted-tube,thin-shell,shifted-cylinder,"
                                     "two-leaning-tubes,converging-tubes,thin-oblique-sheet,tiled-ball,tilted-vessel";
const char * const QuickPhantoms = "sphere,two-bodies-two-labels";

// ------------------------------------------------------------------------------------------
// One interpolation in a child process.

/** What one child does: interpolate the sparse map `Sparse` with `Method`, write the result to
 * `Result` and "ok SECONDS" or "error MESSAGE" to `Status`. Method "noop": exit at once. */
struct RunRequest
{
  std::string                      Method;
  int                              Axis = 2;
  int                              Threads = 1;
  int                              TimeoutSeconds = 0;
  std::string                      Sparse;
  std::string                      Result;
  std::string                      Status;
  std::vector<itk::IndexValueType> Annotated;

  std::string
  Encode() const
  {
    std::vector<std::string> slices;
    for (const auto s : Annotated)
    {
      slices.push_back(std::to_string(s));
    }
    return Join({ Method,
                  std::to_string(Axis),
                  std::to_string(Threads),
                  std::to_string(TimeoutSeconds),
                  Sparse,
                  Result,
                  Status,
                  Join(slices, ",") },
                "\t");
  }

  static RunRequest
  Decode(const std::string & line)
  {
    std::vector<std::string> fields;
    std::stringstream        in(line);
    std::string              field;
    while (std::getline(in, field, '\t'))
    {
      fields.push_back(field);
    }
    RunRequest r;
    if (fields.size() < 7)
    {
      r.Method = "bad-request";
      return r;
    }
    r.Method = fields[0];
    r.Axis = std::atoi(fields[1].c_str());
    r.Threads = std::atoi(fields[2].c_str());
    r.TimeoutSeconds = std::atoi(fields[3].c_str());
    r.Sparse = fields[4];
    r.Result = fields[5];
    r.Status = fields[6];
    if (fields.size() > 7)
    {
      for (const auto & s : SplitList(fields[7]))
      {
        r.Annotated.push_back(std::atoll(s.c_str()));
      }
    }
    return r;
  }
};

/** The child: reads the sparse map, runs the filter (timing its Update), writes the result and
 * its status, and exits without running the parent's exit handlers. */
[[noreturn]] void
RunChild(const RunRequest & r)
{
  if (r.Method == "noop")
  {
    _exit(0);
  }
  if (r.TimeoutSeconds > 0)
  {
    alarm(static_cast<unsigned int>(r.TimeoutSeconds));
  }
  int                code = 0;
  std::ostringstream status;
  try
  {
    MethodEnum method;
    if (!dgi::MethodFromName(r.Method, method))
    {
      throw std::runtime_error("unknown method '" + r.Method + "'");
    }
    itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(static_cast<itk::ThreadIdType>(r.Threads));
    auto reader = itk::ImageFileReader<ImageType>::New();
    reader->SetFileName(r.Sparse);
    reader->Update();
    ImageType::Pointer sparse = reader->GetOutput();
    sparse->DisconnectPipeline();
    reader = nullptr;

    auto filter = FilterType::New();
    filter->SetInput(sparse);
    filter->SetMethod(method);
    filter->SetSliceAxis(r.Axis);
    // Every label was outlined on every annotated slice: a label absent there ends before it.
    filter->SetAnnotatedSlices(r.Annotated);
    filter->SetNumberOfWorkUnits(static_cast<itk::ThreadIdType>(r.Threads));
    const auto start = std::chrono::steady_clock::now();
    filter->Update();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    auto writer = itk::ImageFileWriter<ImageType>::New();
    writer->SetFileName(r.Result);
    writer->SetInput(filter->GetOutput());
    writer->UseCompressionOff();
    writer->Update();
    status << "ok " << std::setprecision(17) << seconds;
  }
  catch (const itk::ExceptionObject & e)
  {
    status << "error " << dgi::OneLine(e.GetDescription());
    code = 3;
  }
  catch (const std::exception & e)
  {
    status << "error " << dgi::OneLine(e.what());
    code = 3;
  }
  catch (...)
  {
    status << "error unknown exception";
    code = 3;
  }
  std::ofstream out(r.Status);
  out << status.str() << '\n';
  out.close();
  _exit(out ? code : 4);
}

bool
WriteAll(int fd, const std::string & text)
{
  std::size_t done = 0;
  while (done < text.size())
  {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR)
    {
      continue;
    }
    if (n <= 0)
    {
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

/** The helper process: for each request line, forks a child that runs it, waits for it with
 * wait4 and answers "exit CODE MAXRSS_KIB", "signal SIGNAL MAXRSS_KIB" or "forkfail ERRNO 0". */
[[noreturn]] void
Serve(int requests, int replies)
{
  FILE *  in = fdopen(requests, "r");
  char *  line = nullptr;
  size_t  capacity = 0;
  ssize_t length = 0;
  while (in && (length = getline(&line, &capacity, in)) > 0)
  {
    std::string text(line, static_cast<std::size_t>(length));
    if (!text.empty() && text.back() == '\n')
    {
      text.pop_back();
    }
    const RunRequest request = RunRequest::Decode(text);
    const pid_t      pid = fork();
    if (pid == 0)
    {
      close(requests);
      close(replies);
      RunChild(request);
    }
    std::ostringstream reply;
    if (pid < 0)
    {
      reply << "forkfail " << errno << " 0\n";
    }
    else
    {
      int           wstatus = 0;
      struct rusage usage;
      std::memset(&usage, 0, sizeof(usage));
      while (wait4(pid, &wstatus, 0, &usage) < 0 && errno == EINTR)
      {}
      if (WIFSIGNALED(wstatus))
      {
        reply << "signal " << WTERMSIG(wstatus) << ' ' << usage.ru_maxrss << '\n';
      }
      else
      {
        reply << "exit " << WEXITSTATUS(wstatus) << ' ' << usage.ru_maxrss << '\n';
      }
    }
    if (!WriteAll(replies, reply.str()))
    {
      break;
    }
  }
  _exit(0);
}

/** What came back from one run. */
struct RunOutcome
{
  bool        Ok = false;
  std::string Error;
  double      Seconds = 0.0;
  double      PeakMiB = -1.0; // < 0: not measured
};

/** The benchmark's side of the helper process. */
class Runner
{
public:
  Runner()
  {
    int requests[2], replies[2];
    if (pipe(requests) != 0 || pipe(replies) != 0)
    {
      throw std::runtime_error(std::string("cannot create pipes: ") + std::strerror(errno));
    }
    // Nothing buffered may be written twice by the copies.
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    m_Pid = fork();
    if (m_Pid < 0)
    {
      throw std::runtime_error(std::string("cannot fork: ") + std::strerror(errno));
    }
    if (m_Pid == 0)
    {
      close(requests[1]);
      close(replies[0]);
      Serve(requests[0], replies[1]);
    }
    close(requests[0]);
    close(replies[1]);
    m_Requests = requests[1];
    m_Replies = fdopen(replies[0], "r");
  }

  ~Runner()
  {
    if (m_Requests >= 0)
    {
      close(m_Requests);
    }
    if (m_Replies)
    {
      std::fclose(m_Replies);
    }
    int wstatus = 0;
    while (waitpid(m_Pid, &wstatus, 0) < 0 && errno == EINTR)
    {}
  }

  Runner(const Runner &) = delete;
  Runner &
  operator=(const Runner &) = delete;

  RunOutcome
  Run(const RunRequest & request)
  {
    std::error_code ec;
    std::filesystem::remove(request.Result, ec);
    std::filesystem::remove(request.Status, ec);
    RunOutcome outcome;
    char *     line = nullptr;
    size_t     capacity = 0;
    if (!WriteAll(m_Requests, request.Encode() + "\n") || getline(&line, &capacity, m_Replies) <= 0)
    {
      std::free(line);
      throw std::runtime_error("the helper process that runs the interpolations has gone");
    }
    std::istringstream reply(line);
    std::free(line);
    std::string kind;
    long        value = 0, maxrss = 0;
    reply >> kind >> value >> maxrss;
    if (kind == "forkfail")
    {
      outcome.Error = std::string("cannot fork: ") + std::strerror(static_cast<int>(value));
      return outcome;
    }
    outcome.PeakMiB = static_cast<double>(maxrss) / 1024.0; // ru_maxrss is in KiB on Linux
    std::string   word, message;
    std::ifstream status(request.Status);
    if (status >> word)
    {
      std::getline(status >> std::ws, message);
    }
    if (kind == "exit" && value == 0 && (request.Method == "noop" || word == "ok"))
    {
      outcome.Ok = true;
      outcome.Seconds = word == "ok" ? std::strtod(message.c_str(), nullptr) : 0.0;
    }
    else if (word == "error")
    {
      outcome.Error = message;
    }
    else if (kind == "signal" && value == SIGALRM)
    {
      outcome.Error = "timed out after " + std::to_string(request.TimeoutSeconds) + " s (--timeout)";
    }
    else if (kind == "signal" && value == SIGKILL)
    {
      outcome.Error = "killed (SIGKILL; out of memory?)";
    }
    else if (kind == "signal")
    {
      outcome.Error = "crashed: " + std::string(strsignal(static_cast<int>(value)));
    }
    else
    {
      outcome.Error = "exited with status " + std::to_string(value) + " without a result";
    }
    return outcome;
  }

private:
  pid_t  m_Pid = -1;
  int    m_Requests = -1;
  FILE * m_Replies = nullptr;
};

/** Runs each request of `requests` (one per method, each with its own result file) once, and
 * then in rounds, the requests in turn, each again (in a fresh child) while its runs so far
 * took less than `budget` seconds in all, up to `runs` runs. Taking the methods in turn spreads
 * a slow spell of the machine over all of them, instead of over one method's runs. Each
 * outcome has the median time and the largest peak; the last run's result is left in the
 * request's result file. A rerun that fails, or whose result differs from the first run's,
 * fails its outcome. */
std::vector<RunOutcome>
RunInRounds(Runner & runner, const std::vector<RunRequest> & requests, int runs, double budget)
{
  const std::size_t                n = requests.size();
  std::vector<RunOutcome>          outcomes(n);
  std::vector<std::string>         expected(n);
  std::vector<std::vector<double>> times(n);
  std::vector<double>              total(n, 0.0);
  for (int round = 0; round < runs; ++round)
  {
    for (std::size_t m = 0; m < n; ++m)
    {
      if (round > 0 && (!outcomes[m].Ok || total[m] >= budget))
      {
        continue;
      }
      const RunOutcome outcome = runner.Run(requests[m]);
      if (!outcome.Ok)
      {
        outcomes[m] = outcome;
        continue;
      }
      if (round == 0)
      {
        outcomes[m] = outcome;
        if (runs > 1 && outcome.Seconds < budget)
        {
          expected[m] = dgi::test::ReadFile(requests[m].Result);
        }
      }
      else if (dgi::test::ReadFile(requests[m].Result) != expected[m])
      {
        outcomes[m] = RunOutcome();
        outcomes[m].Error = "run " + std::to_string(round + 1) + " gave another result than run 1";
        continue;
      }
      else
      {
        outcomes[m].PeakMiB = std::max(outcomes[m].PeakMiB, outcome.PeakMiB);
      }
      times[m].push_back(outcome.Seconds);
      total[m] += outcome.Seconds;
    }
  }
  for (std::size_t m = 0; m < n; ++m)
  {
    auto & t = times[m];
    if (outcomes[m].Ok && !t.empty())
    {
      std::sort(t.begin(), t.end());
      const std::size_t k = t.size();
      outcomes[m].Seconds = k % 2 == 1 ? t[k / 2] : 0.5 * (t[k / 2 - 1] + t[k / 2]);
    }
  }
  return outcomes;
}

/** A temporary folder, removed with everything in it when the benchmark ends. */
class TempFolder
{
public:
  TempFolder()
  {
    std::string pattern = (std::filesystem::temp_directory_path() / "dgi-benchmark-XXXXXX").string();
    if (!mkdtemp(pattern.data()))
    {
      throw std::runtime_error("cannot create a temporary folder: " + std::string(std::strerror(errno)));
    }
    m_Path = pattern;
  }
  ~TempFolder()
  {
    std::error_code ec;
    std::filesystem::remove_all(m_Path, ec);
  }
  TempFolder(const TempFolder &) = delete;
  TempFolder &
  operator=(const TempFolder &) = delete;
  std::string
  File(const std::string & name) const
  {
    return (m_Path / name).string();
  }

private:
  std::filesystem::path m_Path;
};

// ------------------------------------------------------------------------------------------
// Cases and measures.

struct Case
{
  std::string         Name;
  bool                IsPhantom = false;
  dgi::phantom::Shape Shape = dgi::phantom::Shape::Sphere;
  unsigned int        Size = 0;
  dgi::ImageHeader    Header; // maps
};

/** The truth of a case as int labels, with the labels of a map below `minVoxels` removed. */
ImageType::Pointer
LoadTruth(const Case & c, long long minVoxels, std::vector<int> & labels)
{
  ImageType::Pointer truth;
  if (c.IsPhantom)
  {
    const auto phantom = dgi::phantom::Rasterise(c.Shape, c.Size);
    truth = ImageType::New();
    truth->SetRegions(phantom->GetLargestPossibleRegion());
    truth->CopyInformation(phantom);
    truth->Allocate();
    const std::size_t n = phantom->GetBufferedRegion().GetNumberOfPixels();
    std::copy(phantom->GetBufferPointer(), phantom->GetBufferPointer() + n, truth->GetBufferPointer());
  }
  else
  {
    truth = dgi::tools::ReadTruth(c.Header);
  }
  const std::size_t        n = truth->GetBufferedRegion().GetNumberOfPixels();
  int *                    t = truth->GetBufferPointer();
  std::map<int, long long> counts;
  for (std::size_t i = 0; i < n; ++i)
  {
    if (t[i] != 0)
    {
      ++counts[t[i]];
    }
  }
  std::vector<std::string> dropped;
  std::set<int>            drop;
  labels.clear();
  for (const auto & lc : counts)
  {
    if (!c.IsPhantom && lc.second < minVoxels)
    {
      drop.insert(lc.first);
      dropped.push_back(std::to_string(lc.first) + " (" + std::to_string(lc.second) + ")");
    }
    else
    {
      labels.push_back(lc.first);
    }
  }
  if (!drop.empty())
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      if (t[i] != 0 && drop.count(t[i]))
      {
        t[i] = 0;
      }
    }
    std::cerr << ToolName << ": " << c.Name << ": removed labels with fewer than " << minVoxels
              << " voxels (--min-voxels): " << Join(dropped, ", ") << std::endl;
  }
  return truth;
}

/** Bounding boxes, inside a region, of each label of an image and (key 0) of all labels. */
struct Box
{
  itk::Index<3> Lower;
  itk::Index<3> Upper;
  bool          Empty = true;

  void
  Add(const itk::Index<3> & i)
  {
    for (unsigned int d = 0; d < 3; ++d)
    {
      Lower[d] = Empty ? i[d] : std::min(Lower[d], i[d]);
      Upper[d] = Empty ? i[d] : std::max(Upper[d], i[d]);
    }
    Empty = false;
  }
  void
  Add(const Box & b)
  {
    if (!b.Empty)
    {
      Add(b.Lower);
      Add(b.Upper);
    }
  }
};

std::map<int, Box>
LabelBoxes(const ImageType * image, const RegionType & region)
{
  std::map<int, Box>                                boxes;
  Box *                                             last = nullptr;
  int                                               lastLabel = 0;
  itk::ImageRegionConstIteratorWithIndex<ImageType> it(image, region);
  for (; !it.IsAtEnd(); ++it)
  {
    const int v = it.Get();
    if (v == 0)
    {
      continue;
    }
    if (!last || v != lastLabel)
    {
      last = &boxes[v];
      lastLabel = v;
    }
    last->Add(it.GetIndex());
  }
  Box all;
  for (const auto & b : boxes)
  {
    all.Add(b.second);
  }
  boxes[0] = all;
  return boxes;
}

/** The part of `slab` where a label's masks can differ from empty: the box of its voxels in
 * the truth and the result, one voxel wider (so that masks do not touch the crop's faces
 * inside the slab), within the slab. Dice, volume, components, boundary voxels and the
 * distances between boundaries are the same there as on the whole slab. */
RegionType
Crop(const std::map<int, Box> & truthBoxes, const std::map<int, Box> & resultBoxes, int label, const RegionType & slab)
{
  Box box;
  for (const auto * boxes : { &truthBoxes, &resultBoxes })
  {
    const auto b = boxes->find(label);
    if (b != boxes->end())
    {
      box.Add(b->second);
    }
  }
  RegionType crop;
  if (box.Empty)
  {
    // Both masks empty: one voxel of the slab gives the same (empty) measures.
    crop.SetIndex(slab.GetIndex());
    crop.SetSize({ { 1, 1, 1 } });
    return crop;
  }
  for (unsigned int d = 0; d < 3; ++d)
  {
    const itk::IndexValueType lo = std::max(box.Lower[d] - 1, slab.GetIndex(d));
    const itk::IndexValueType hi =
      std::min(box.Upper[d] + 1, slab.GetIndex(d) + static_cast<itk::IndexValueType>(slab.GetSize(d)) - 1);
    crop.SetIndex(d, lo);
    crop.SetSize(d, static_cast<itk::SizeValueType>(hi - lo + 1));
  }
  return crop;
}

// ------------------------------------------------------------------------------------------
// The table.

const std::vector<std::string> &
Header()
{
  static const std::vector<std::string> header = { "case",       "k",       "method",   "label",
                                                   "kept",       "dice",    "hd95_mm",  "vol_err_pct",
                                                   "components", "seconds", "peak_mib", "error" };
  return header;
}

const std::vector<bool> LeftAligned = {
  true, false, true, true, false, false, false, false, false, false, false, true
};

struct Table
{
  std::vector<std::vector<std::string>> Rows;

  bool
  HasErrors() const
  {
    return std::any_of(Rows.begin(), Rows.end(), [](const std::vector<std::string> & r) { return !r.back().empty(); });
  }

  void
  Print(std::ostream & out) const
  {
    if (HasErrors())
    {
      dgi::tools::PrintTable(out, Header(), Rows, LeftAligned);
      return;
    }
    std::vector<std::vector<std::string>> rows;
    for (const auto & r : Rows)
    {
      rows.emplace_back(r.begin(), r.end() - 1);
    }
    dgi::tools::PrintTable(out, std::vector<std::string>(Header().begin(), Header().end() - 1), rows, LeftAligned);
  }
};

std::vector<int>
ParsePositiveList(const std::string & text, const std::string & option, long long minimum)
{
  std::vector<int> values;
  for (const auto v : dgi::ParseIntegerList(text, option))
  {
    if (v < minimum || v > 100000)
    {
      throw dgi::InputError(option + ": each value must be between " + std::to_string(minimum) + " and 100000; got " +
                            std::to_string(v));
    }
    if (std::find(values.begin(), values.end(), static_cast<int>(v)) == values.end())
    {
      values.push_back(static_cast<int>(v));
    }
  }
  return values;
}

bool
IsMapFile(const std::filesystem::path & path)
{
  std::string name = path.filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char ch) { return std::tolower(ch); });
  for (const char * ext : { ".nii.gz", ".nrrd", ".nii", ".mha" })
  {
    const std::string e(ext);
    if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0)
    {
      return true;
    }
  }
  return false;
}

std::string
MapName(const std::string & path)
{
  std::string name = std::filesystem::path(path).filename().string();
  std::string lower = name;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char ch) { return std::tolower(ch); });
  for (const char * ext : { ".nii.gz", ".nrrd", ".nii", ".mha", ".nhdr", ".mhd" })
  {
    const std::string e(ext);
    if (lower.size() > e.size() && lower.compare(lower.size() - e.size(), e.size(), e) == 0)
    {
      return name.substr(0, name.size() - e.size());
    }
  }
  return name;
}

/** The files of --maps: files as given, folders searched recursively for label maps. */
std::vector<std::string>
ExpandMaps(const std::string & text)
{
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  std::set<std::string>    seen;
  auto                     add = [&files, &seen](const fs::path & p) {
    std::error_code ec;
    const auto      canonical = fs::weakly_canonical(p, ec).string();
    if (seen.insert(ec ? p.string() : canonical).second)
    {
      files.push_back(p.string());
    }
  };
  for (const auto & item : SplitList(text))
  {
    if (item.empty())
    {
      throw dgi::InputError("--maps has an empty item: '" + text + "'");
    }
    std::error_code ec;
    if (fs::is_directory(item, ec))
    {
      std::vector<fs::path> found;
      for (fs::recursive_directory_iterator it(item, fs::directory_options::follow_directory_symlink, ec), end;
           !ec && it != end;
           it.increment(ec))
      {
        if (it->is_regular_file(ec) && IsMapFile(it->path()))
        {
          found.push_back(it->path());
        }
      }
      if (ec)
      {
        throw dgi::InputError("--maps: cannot list folder " + item + ": " + ec.message());
      }
      if (found.empty())
      {
        throw dgi::InputError("--maps: folder " + item + " holds no .nii.gz, .nrrd, .nii or .mha file");
      }
      std::sort(found.begin(), found.end());
      for (const auto & p : found)
      {
        add(p);
      }
    }
    else if (fs::exists(item, ec))
    {
      add(item);
    }
    else
    {
      throw dgi::InputError("--maps: no such file or folder: " + item);
    }
  }
  return files;
}

int
Run(int argc, char * argv[])
{
  TCLAP::CmdLine cmd(
    "Benchmarks the interpolation methods on phantoms and label maps: keeps every k-th slice of each truth, "
    "interpolates it with each method in a child process of its own and prints one row per case, k, method and "
    "label row: kept slices holding the label, Dice, 95% Hausdorff distance (mm), volume error (%), connected "
    "components (truth->result) inside the span of the kept slices, the wall time of the filter's Update (s) and "
    "the child process's peak resident memory (MiB, including its input and output images and the process's "
    "baseline). Multi-label cases give the rows all (union) and mean (over the labels) unless --per-label.",
    ' ',
    "0.1.0");
  cmd.setExceptionHandling(false);
  TCLAP::ValueArg<std::string> phantomsArg(
    "",
    "phantoms",
    "Comma-separated phantoms, or none (default: all: " + std::string(DefaultPhantoms) + ").",
    false,
    DefaultPhantoms,
    "p,..",
    cmd);
  TCLAP::ValueArg<std::string> sizesArg("",
                                        "sizes",
                                        "Comma-separated phantom sizes in voxels along each axis (default 160,256).",
                                        false,
                                        "160,256",
                                        "N,..",
                                        cmd);
  TCLAP::ValueArg<std::string> mapsArg("",
                                       "maps",
                                       "Comma-separated label maps (NRRD, NIfTI, MetaImage); a folder means every "
                                       ".nii.gz, .nrrd, .nii and .mha file in it, recursively (default none).",
                                       false,
                                       "none",
                                       "FILE|DIR,..",
                                       cmd);
  TCLAP::ValueArg<std::string> ksArg("",
                                     "ks",
                                     "Comma-separated k: keep every k-th slice (k >= 2; default 2,3,4,5,6,7,8).",
                                     false,
                                     "2,3,4,5,6,7,8",
                                     "k,..",
                                     cmd);
  TCLAP::ValueArg<std::string> methodsArg(
    "",
    "methods",
    "Comma-separated methods (default all: " + Join(dgi::tools::MethodNames(), ",") + ").",
    false,
    Join(dgi::tools::MethodNames(), ","),
    "m,..",
    cmd);
  TCLAP::ValueArg<int> axisArg("", "axis", "Axis of the kept slices: 0, 1 or 2 (default 2).", false, 2, "A", cmd);
  TCLAP::ValueArg<int> threadsArg(
    "", "threads", "Threads of the filter and of the measures (default 2).", false, 2, "N", cmd);
  TCLAP::SwitchArg           perLabelArg("", "per-label", "Also print one row per label of multi-label cases.", cmd);
  TCLAP::ValueArg<long long> minVoxelsArg(
    "",
    "min-voxels",
    "Remove the labels of a label map with fewer voxels than this from its truth first (stray voxels; default 500, 0 "
    "keeps all). Phantoms are kept whole.",
    false,
    500,
    "N",
    cmd);
  TCLAP::ValueArg<int>         timeoutArg("",
                                  "timeout",
                                  "Stop an interpolation after this many seconds; its row says so (default 0: no "
                                          "limit).",
                                  false,
                                  0,
                                  "S",
                                  cmd);
  TCLAP::ValueArg<int>         runsArg("",
                               "runs",
                               "Run an interpolation up to this many times (each in a fresh process) while its runs "
                                       "so far took less than --run-budget seconds; seconds is their median (default 5; 1: "
                                       "one run).",
                               false,
                               5,
                               "N",
                               cmd);
  TCLAP::ValueArg<double>      runBudgetArg("",
                                       "run-budget",
                                       "Seconds of runs after which an interpolation is not run again (default 1).",
                                       false,
                                       1.0,
                                       "S",
                                       cmd);
  TCLAP::ValueArg<std::string> tsvArg(
    "", "tsv", "Also write the table, tab-separated with a header line, to FILE.", false, "", "FILE", cmd);
  TCLAP::SwitchArg quickArg("",
                            "quick",
                            "Smoke run: phantoms " + std::string(QuickPhantoms) +
                              " at size 64 and k = 4 (options given explicitly still apply).",
                            cmd);
  cmd.parse(argc, argv);

  const bool quick = quickArg.getValue();
  // Options first.
  std::vector<dgi::phantom::Shape> shapes;
  std::vector<std::string>         shapeNames;
  {
    const std::string text = phantomsArg.isSet() ? phantomsArg.getValue() : (quick ? QuickPhantoms : DefaultPhantoms);
    if (text != "none" && !text.empty())
    {
      for (const auto & name : SplitList(text))
      {
        dgi::phantom::Shape shape;
        if (!dgi::phantom::FromName(name, shape))
        {
          std::vector<std::string> valid;
          for (const auto & n : dgi::phantom::Names())
          {
            valid.push_back(n.first);
          }
          throw dgi::InputError("unknown phantom '" + name + "' in --phantoms; valid phantoms: " + Join(valid, ", ") +
                                " (or none)");
        }
        if (std::find(shapeNames.begin(), shapeNames.end(), name) == shapeNames.end())
        {
          shapes.push_back(shape);
          shapeNames.push_back(name);
        }
      }
    }
  }
  const auto sizes =
    ParsePositiveList(sizesArg.isSet() ? sizesArg.getValue() : (quick ? "64" : "160,256"), "--sizes", 8);
  const auto ks = ParsePositiveList(ksArg.isSet() ? ksArg.getValue() : (quick ? "4" : "2,3,4,5,6,7,8"), "--ks", 2);
  std::vector<std::string> methods;
  for (const auto & name : SplitList(methodsArg.getValue()))
  {
    MethodEnum method;
    if (!dgi::MethodFromName(name, method))
    {
      throw dgi::InputError("unknown method '" + name +
                            "' in --methods; valid methods: " + Join(dgi::tools::MethodNames(), ", "));
    }
    if (std::find(methods.begin(), methods.end(), name) == methods.end())
    {
      methods.push_back(name);
    }
  }
  if (methods.empty())
  {
    throw dgi::InputError("--methods is empty; valid methods: " + Join(dgi::tools::MethodNames(), ", "));
  }
  const int axis = axisArg.getValue();
  if (axis < 0 || axis > 2)
  {
    throw dgi::InputError("--axis must be 0, 1 or 2; got " + std::to_string(axis));
  }
  const int threads = threadsArg.getValue();
  if (threads < 1)
  {
    throw dgi::InputError("--threads must be at least 1; got " + std::to_string(threads));
  }
  const long long minVoxels = minVoxelsArg.getValue();
  if (minVoxels < 0)
  {
    throw dgi::InputError("--min-voxels must be at least 0; got " + std::to_string(minVoxels));
  }
  const int timeout = timeoutArg.getValue();
  if (timeout < 0)
  {
    throw dgi::InputError("--timeout must be at least 0; got " + std::to_string(timeout));
  }
  const int runs = runsArg.getValue();
  if (runs < 1)
  {
    throw dgi::InputError("--runs must be at least 1; got " + std::to_string(runs));
  }
  const double runBudget = runBudgetArg.getValue();
  if (!(runBudget >= 0.0) || !std::isfinite(runBudget))
  {
    throw dgi::InputError("--run-budget must be a number of seconds, at least 0");
  }

  // The cases, every map's header checked before any work.
  std::vector<Case> cases;
  for (const int size : sizes)
  {
    for (std::size_t p = 0; p < shapes.size(); ++p)
    {
      Case c;
      c.Name = shapeNames[p] + "/" + std::to_string(size);
      c.IsPhantom = true;
      c.Shape = shapes[p];
      c.Size = static_cast<unsigned int>(size);
      cases.push_back(c);
    }
  }
  std::vector<std::string> mapPaths;
  if (mapsArg.getValue() != "none" && !mapsArg.getValue().empty())
  {
    mapPaths = ExpandMaps(mapsArg.getValue());
  }
  {
    std::map<std::string, int> stems;
    for (const auto & path : mapPaths)
    {
      ++stems[MapName(path)];
    }
    for (const auto & path : mapPaths)
    {
      Case c;
      c.Name = stems[MapName(path)] > 1 ? path : MapName(path);
      c.Header = dgi::ReadLabelMapHeader(path, "map");
      cases.push_back(c);
    }
  }
  if (cases.empty())
  {
    throw dgi::InputError("nothing to run: --phantoms none and no --maps");
  }
  const std::string tsvPath = tsvArg.getValue();
  if (tsvArg.isSet())
  {
    if (tsvPath.empty())
    {
      throw dgi::InputError("--tsv needs a file name");
    }
    dgi::tools::CheckTsvPath(tsvPath, "");
    for (const auto & path : mapPaths)
    {
      dgi::tools::CheckTsvPath(tsvPath, path);
    }
  }

  // The helper that forks the interpolations, started before any image exists.
  std::signal(SIGPIPE, SIG_IGN);
  TempFolder temp;
  Runner     runner;
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(static_cast<itk::ThreadIdType>(threads));
  {
    RunRequest noop;
    noop.Method = "noop";
    noop.Sparse = noop.Result = temp.File("none.nrrd");
    noop.Status = temp.File("noop.txt");
    const auto baseline = runner.Run(noop);
    std::cerr << ToolName << ": baseline: a child that does nothing peaks at " << Fixed(baseline.PeakMiB, 1)
              << " MiB (included in peak_mib)" << std::endl;
  }

  Table             table;
  bool              failed = false;
  const std::size_t total = cases.size() * ks.size() * methods.size();
  std::size_t       done = 0;
  const bool        perLabel = perLabelArg.getValue();
  auto              row = [](const std::string & name,
                const std::string & k,
                const std::string & method,
                const std::string & label,
                const std::string & kept) {
    std::vector<std::string> cells(Header().size(), "-");
    cells[0] = name;
    cells[1] = k;
    cells[2] = method;
    cells[3] = label;
    cells[4] = kept;
    cells.back() = "";
    return cells;
  };
  for (const auto & c : cases)
  {
    std::vector<int>   labels;
    ImageType::Pointer truth;
    try
    {
      truth = LoadTruth(c, minVoxels, labels);
      if (labels.empty())
      {
        throw dgi::InputError("no voxel has a label");
      }
    }
    catch (const std::exception & e)
    {
      auto cells = row(c.Name, "-", "-", "-", "-");
      cells.back() = "cannot load: " + dgi::OneLine(e.what());
      table.Rows.push_back(cells);
      failed = true;
      done += ks.size() * methods.size();
      std::cerr << ToolName << ": " << c.Name << ": " << cells.back() << std::endl;
      continue;
    }
    const bool multi = labels.size() > 1;
    for (const int k : ks)
    {
      const auto sparse =
        dgi::tools::Sparsify(truth.GetPointer(), labels, static_cast<unsigned int>(axis), static_cast<unsigned int>(k));
      if (sparse.Kept.size() < 2)
      {
        auto cells = row(c.Name, std::to_string(k), "-", "-", std::to_string(sparse.Kept.size()));
        cells.back() =
          "skipped: " + std::to_string(sparse.Kept.size()) + " kept slice(s) hold a label; interpolation needs two";
        table.Rows.push_back(cells);
        done += methods.size();
        std::cerr << ToolName << ": " << c.Name << " k=" << k << ": " << cells.back() << std::endl;
        continue;
      }
      const auto slab = dgi::evaluation::Slab(
        truth.GetPointer(), static_cast<unsigned int>(axis), sparse.Kept.front(), sparse.Kept.back());
      const auto truthBoxes = LabelBoxes(truth, slab);
      RunRequest request;
      request.Axis = axis;
      request.Threads = threads;
      request.TimeoutSeconds = timeout;
      request.Sparse = temp.File("sparse.nrrd");
      request.Status = temp.File("status.txt");
      request.Annotated = sparse.Annotated;
      {
        auto writer = itk::ImageFileWriter<ImageType>::New();
        writer->SetFileName(request.Sparse);
        writer->SetInput(sparse.Image);
        writer->UseCompressionOff();
        writer->Update();
      }
      std::vector<RunRequest> requests;
      for (const auto & method : methods)
      {
        requests.push_back(request);
        requests.back().Method = method;
        requests.back().Result = temp.File("result-" + method + ".nrrd");
      }
      const std::vector<RunOutcome> outcomes = RunInRounds(runner, requests, runs, runBudget);
      for (std::size_t m = 0; m < methods.size(); ++m)
      {
        const std::string & method = methods[m];
        const RunOutcome &  outcome = outcomes[m];
        ++done;
        std::ostringstream progress;
        progress << ToolName << ": [" << done << "/" << total << "] " << c.Name << " k=" << k << " " << method << ": ";
        const std::string peak = outcome.PeakMiB < 0 ? "-" : Fixed(outcome.PeakMiB, 1);
        if (!outcome.Ok)
        {
          auto cells = row(c.Name, std::to_string(k), method, "-", "-");
          cells[10] = peak;
          cells.back() = "failed: " + outcome.Error;
          table.Rows.push_back(cells);
          failed = true;
          std::cerr << progress.str() << cells.back() << std::endl;
          continue;
        }
        ImageType::Pointer result;
        try
        {
          auto reader = itk::ImageFileReader<ImageType>::New();
          reader->SetFileName(requests[m].Result);
          reader->Update();
          result = reader->GetOutput();
        }
        catch (const itk::ExceptionObject & e)
        {
          auto cells = row(c.Name, std::to_string(k), method, "-", "-");
          cells[10] = peak;
          cells.back() = "failed: cannot read the result: " + dgi::OneLine(e.GetDescription());
          table.Rows.push_back(cells);
          failed = true;
          std::cerr << progress.str() << cells.back() << std::endl;
          continue;
        }
        const auto resultBoxes = LabelBoxes(result, slab);
        auto       scores = [&](int label) {
          return dgi::evaluation::Compare(
            result.GetPointer(), truth.GetPointer(), label, Crop(truthBoxes, resultBoxes, label, slab));
        };
        auto scoreRow = [&](const std::string & label, const std::string & kept, const dgi::evaluation::Scores & s) {
          auto cells = row(c.Name, std::to_string(k), method, label, kept);
          cells[5] = Fixed(s.Dice, 4);
          cells[6] = Fixed(s.Hausdorff95, 2);
          cells[7] = Fixed(s.VolumeErrorPercent, 2);
          cells[8] = std::to_string(s.TruthComponents) + "->" + std::to_string(s.ResultComponents);
          cells[9] = Fixed(outcome.Seconds, 3);
          cells[10] = peak;
          return cells;
        };
        std::vector<std::vector<std::string>> labelRows;
        double                                dice = 0.0, hd95 = 0.0, volume = 0.0;
        if (multi)
        {
          for (std::size_t l = 0; l < labels.size(); ++l)
          {
            const auto s = scores(labels[l]);
            labelRows.push_back(scoreRow(std::to_string(labels[l]), std::to_string(sparse.LabelKept[l].size()), s));
            dice += s.Dice;
            hd95 += s.Hausdorff95;
            volume += s.VolumeErrorPercent;
          }
        }
        const auto all = scoreRow("all", std::to_string(sparse.Kept.size()), scores(0));
        if (perLabel)
        {
          table.Rows.insert(table.Rows.end(), labelRows.begin(), labelRows.end());
        }
        table.Rows.push_back(all);
        progress << Fixed(outcome.Seconds, 3) << " s, " << peak << " MiB, dice " << all[5];
        if (multi)
        {
          const double n = static_cast<double>(labels.size());
          auto         mean = row(c.Name, std::to_string(k), method, "mean", "-");
          mean[5] = Fixed(dice / n, 4);
          mean[6] = Fixed(hd95 / n, 2);
          mean[7] = Fixed(volume / n, 2);
          mean[9] = Fixed(outcome.Seconds, 3);
          mean[10] = peak;
          table.Rows.push_back(mean);
          progress << ", mean dice " << mean[5];
        }
        std::cerr << progress.str() << std::endl;
      }
    }
    if (tsvArg.isSet())
    {
      dgi::tools::WriteTsv(tsvPath, Header(), table.Rows); // after each case: a partial table survives a crash
    }
  }

  table.Print(std::cout);
  if (tsvArg.isSet())
  {
    dgi::tools::WriteTsv(tsvPath, Header(), table.Rows);
  }
  return failed ? 2 : 0;
}
} // namespace

int
main(int argc, char * argv[])
{
  return dgi::RunCommandLineTool(ToolName, [&] { return Run(argc, argv); });
}
