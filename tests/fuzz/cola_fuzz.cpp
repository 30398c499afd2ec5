// libFuzzer target: the CoLa-A framer and every decoder on arbitrary bytes.
// Properties checked besides "no crash, no leak, bounded memory": a decoded scan re-encodes to a
// telegram that decodes to the same encoding (the codec is a bijection on what it accepts).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "sensor/cola_commands.h"
#include "sensor/cola_framer.h"
#include "sensor/scan_data_telegram.h"

using namespace lidarmap::sensor;

namespace {

void decodeAll(const std::string& p) {
  auto t = cola::decodeScanData(p);
  if (t) {
    (void)cola::validate(*t);
    OutputRange r;
    (void)cola::validate(*t, &r);
    auto scan = cola::toLaserScan(*t);
    (void)scan.validCount();
    const std::string again = cola::encodeScanData(*t);
    auto t2 = cola::decodeScanData(again);
    if (!t2 || cola::encodeScanData(*t2) != again) std::abort();
  }
  (void)cola::commandHead(p);
  (void)cola::sopasError(p);
  (void)cola::decodeSetAccessModeReply(p);
  (void)cola::decodeScanConfigReply(p);
  (void)cola::decodeSetScanConfigReply(p);
  (void)cola::decodeScanDataContentRequest(p);
  (void)cola::decodeWriteReply(p, "LMDscandatacfg");
  (void)cola::decodeOutputRangeReply(p);
  (void)cola::decodeWriteOutputRangeRequest(p);
  (void)cola::decodeMeanFilterRequest(p);
  (void)cola::decodeMeanFilterReply(p);
  (void)cola::decodeMethodReply(p, "Run");
  (void)cola::decodeStatusReply(p);
  (void)cola::decodeDeviceIdentReply(p);
  (void)cola::decodeScanDataSubscriptionReply(p);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  // The first byte picks the read size, so frames split over reads are exercised.
  const std::size_t chunk = 1 + data[0] % 97;
  cola::Framer framer(16 * 1024);
  const char* bytes = reinterpret_cast<const char*>(data + 1);
  std::size_t n = size - 1;
  for (std::size_t pos = 0; pos < n; pos += chunk) {
    framer.feed(bytes + pos, std::min(chunk, n - pos));
    while (auto f = framer.next()) decodeAll(*f);
    if (framer.bufferedBytes() > 16 * 1024 + chunk + 1) std::abort();  // the bound holds
  }
  // The input as one unframed payload, too.
  decodeAll(std::string(bytes, n));
  return 0;
}
