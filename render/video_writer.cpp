#include "render/video_writer.h"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace turnlab::render {

namespace {

bool IsExecutableFile(const std::filesystem::path& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

// the last `max` bytes of what ffmpeg wrote to stderr
std::string ReadTail(int fd, std::size_t max = 4000) {
  if (fd < 0) return {};
  std::string text;
  if (::lseek(fd, 0, SEEK_SET) < 0) return {};
  char buf[4096];
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) text.append(buf, static_cast<size_t>(n));
  if (text.size() > max) text = "..." + text.substr(text.size() - max);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

// writes all bytes to a pipe with SIGPIPE blocked for this thread; false on EPIPE / error
bool WriteAll(int fd, const std::uint8_t* data, std::size_t size) {
  sigset_t pipe_set, old_set;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  sigset_t pending;
  sigpending(&pending);
  const bool was_pending = sigismember(&pending, SIGPIPE) == 1;
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old_set);
  bool ok = true;
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      ok = false;
      break;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  if (!ok && !was_pending) {  // consume the SIGPIPE this write raised
    const timespec zero{0, 0};
    sigtimedwait(&pipe_set, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &old_set, nullptr);
  return ok;
}

}  // namespace

std::filesystem::path FindExecutable(const std::string& program) {
  if (program.empty()) return {};
  if (program.find('/') != std::string::npos) {
    return IsExecutableFile(program) ? std::filesystem::path(program) : std::filesystem::path();
  }
  const char* path_env = std::getenv("PATH");
  const std::string path = path_env != nullptr ? path_env : "/usr/local/bin:/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find(':', start), path.size());
    const std::string dir = path.substr(start, end - start);
    const std::filesystem::path candidate =
        std::filesystem::path(dir.empty() ? "." : dir) / program;
    if (IsExecutableFile(candidate)) return candidate;
    start = end + 1;
  }
  return {};
}

VideoWriter::VideoWriter(const std::filesystem::path& output, int width, int height,
                         const VideoOptions& options)
    : output_(output), width_(width), height_(height) {
  const auto errors = ValidateFields(options, "video.");
  if (!errors.empty()) throw std::invalid_argument("video options: " + errors.front());
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0) {
    throw std::invalid_argument("video size " + std::to_string(width) + "x" +
                                std::to_string(height) +
                                ": H.264 yuv420p needs positive even width and height");
  }
  const std::filesystem::path ffmpeg = FindExecutable(options.ffmpeg);
  if (ffmpeg.empty()) {
    throw std::runtime_error("ffmpeg not found: \"" + options.ffmpeg +
                             "\" is not an executable file" +
                             (options.ffmpeg.find('/') == std::string::npos ? " on PATH" : "") +
                             " (install ffmpeg, e.g. apt-get install ffmpeg, or set the ffmpeg "
                             "path); cannot write " +
                             output.string());
  }
  if (output.has_parent_path()) std::filesystem::create_directories(output.parent_path());
  partial_ = output;
  partial_ += ".partial";

  // stderr goes to an unlinked temporary file: no pipe to drain, read back after exit
  std::string err_template = (std::filesystem::temp_directory_path() / "turnlab-ffmpeg-XXXXXX");
  stderr_fd_ = ::mkstemp(err_template.data());
  if (stderr_fd_ < 0) {
    throw std::runtime_error("cannot create a temporary file for ffmpeg's stderr: " +
                             std::string(std::strerror(errno)));
  }
  ::unlink(err_template.c_str());
  ::fcntl(stderr_fd_, F_SETFD, FD_CLOEXEC);

  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) {
    const int e = errno;
    ::close(stderr_fd_);
    throw std::runtime_error("cannot create a pipe to ffmpeg: " + std::string(std::strerror(e)));
  }
  char size[32], fps[32];
  std::snprintf(size, sizeof size, "%dx%d", width, height);
  std::snprintf(fps, sizeof fps, "%.6g", options.fps);
  std::vector<std::string> args = {ffmpeg.string(),
                                   "-hide_banner",
                                   "-nostats",
                                   "-loglevel",
                                   "error",
                                   "-y",
                                   "-f",
                                   "rawvideo",
                                   "-pix_fmt",
                                   "rgba",
                                   "-s",
                                   size,
                                   "-r",
                                   fps,
                                   "-i",
                                   "-",
                                   "-c:v",
                                   "libx264",
                                   "-preset",
                                   options.preset,
                                   "-pix_fmt",
                                   "yuv420p",
                                   "-f",
                                   "mp4",
                                   partial_.string()};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, stderr_fd_, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fds[0]);
  if (rc != 0) {
    ::close(pipe_fds[1]);
    ::close(stderr_fd_);
    throw std::runtime_error("cannot start " + ffmpeg.string() + ": " + std::strerror(rc));
  }
  pid_ = pid;
  stdin_fd_ = pipe_fds[1];
  ::fcntl(stdin_fd_, F_SETPIPE_SZ, 1 << 20);  // fewer wake-ups per 3.7 MB frame; may fail
  writer_ = std::thread(&VideoWriter::WriterLoop, this);
}

void VideoWriter::WriterLoop() {
  std::vector<std::uint8_t> sending;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return has_queued_ || stop_; });
      if (!has_queued_) return;  // stopped, nothing left
      sending.swap(queued_);
      has_queued_ = false;
    }
    cv_.notify_all();
    if (!WriteAll(stdin_fd_, sending.data(), sending.size())) {
      std::lock_guard lock(mutex_);
      write_failed_ = true;
      cv_.notify_all();
      return;
    }
  }
}

VideoWriter::~VideoWriter() {
  if (!closed_) Finish();
}

void VideoWriter::WriteFrame(const Image& image) {
  if (image.width != width_ || image.height != height_ ||
      image.rgba.size() != static_cast<std::size_t>(width_) * height_ * 4) {
    throw std::invalid_argument("video frame is " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + ", the video " +
                                std::to_string(width_) + "x" + std::to_string(height_));
  }
  if (closed_) throw std::runtime_error("VideoWriter::WriteFrame after Close()");
  if (!WriteAll(stdin_fd_, image.rgba.data(), image.rgba.size())) {
    const std::string error = Finish();
    throw std::runtime_error("ffmpeg stopped reading frame " + std::to_string(frames_) + " of " +
                             output_.string() + ": " + (error.empty() ? "unknown error" : error));
  }
  ++frames_;
}

void VideoWriter::Close() {
  if (closed_) return;
  const std::string error = Finish();
  if (!error.empty())
    throw std::runtime_error("video encoding of " + output_.string() + " failed: " + error);
}

std::string VideoWriter::Finish() {
  closed_ = true;
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (writer_.joinable()) writer_.join();  // sends what is queued, unless the pipe broke
  if (stdin_fd_ >= 0) ::close(stdin_fd_);
  stdin_fd_ = -1;
  std::string error;
  int status = 0;
  pid_t r;
  do {
    r = ::waitpid(pid_, &status, 0);
  } while (r < 0 && errno == EINTR);
  const std::string stderr_text = ReadTail(stderr_fd_);
  if (stderr_fd_ >= 0) ::close(stderr_fd_);
  stderr_fd_ = -1;
  if (r < 0) {
    error = "waitpid failed: " + std::string(std::strerror(errno));
  } else if (WIFSIGNALED(status)) {
    error = "ffmpeg was killed by signal " + std::to_string(WTERMSIG(status));
  } else if (WEXITSTATUS(status) != 0) {
    error = "ffmpeg exited with status " + std::to_string(WEXITSTATUS(status));
  } else if (write_failed_) {
    error = "ffmpeg stopped reading its input";
  } else if (frames_ == 0) {
    error = "no frames were written";
  }
  std::error_code ec;
  if (error.empty()) {
    std::filesystem::rename(partial_, output_, ec);
    if (ec)
      error = "cannot move " + partial_.string() + " to " + output_.string() + ": " + ec.message();
  }
  if (!error.empty()) {
    std::filesystem::remove(partial_, ec);
    if (!stderr_text.empty()) error += "; ffmpeg said: " + stderr_text;
  }
  return error;
}

}  // namespace turnlab::render
