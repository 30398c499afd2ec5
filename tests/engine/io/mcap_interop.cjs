// MCAP interop with Foxglove's own libraries (@mcap/core, @mcap/nodejs,
// @foxglove/rosmsg2-serialization), run by mcap_interop_test.cpp with NODE_PATH set to the
// installed packages.
//   node mcap_interop.cjs write DIR   writes fixtures with @mcap/core's writer (see below)
//   node mcap_interop.cjs read FILE   prints what Foxglove's reader finds in FILE, one line a message
// The fixtures' values follow formulas that the C++ side recomputes: scan i has
// ranges[k] = 1 + 0.001 i + 0.0001 k (ranges[0] = +inf: no return), stamp 1700000000 + i / 50 s;
// odometry i is x = 0.01 i, y = -0.005 i, yaw = 0.002 i.
"use strict";
const fs = require("fs/promises");
const path = require("path");
const { McapWriter, McapIndexedReader } = require("@mcap/core");
const { FileHandleWritable, FileHandleReadable } = require("@mcap/nodejs");
const { MessageWriter, MessageReader } = require("@foxglove/rosmsg2-serialization");
const { parse } = require("@foxglove/rosmsg");
const zstd = require("@foxglove/wasm-zstd");
const lz4 = require("lz4js");

// ros2msg definitions: the message, then each dependency after a separator line and "MSG: name".
const SEP = "\n================================================================================\n";
const dep = (name, body) => `${SEP}MSG: ${name}\n${body}`;
const HEADER =
  dep("std_msgs/Header", "builtin_interfaces/Time stamp\nstring frame_id\n") +
  dep("builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n");
const VECTOR3 = dep("geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n");
const QUATERNION = dep("geometry_msgs/Quaternion", "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n");
const LASER_SCAN =
  "std_msgs/Header header\nfloat32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\n" +
  "float32 time_increment\nfloat32 scan_time\nfloat32 range_min\nfloat32 range_max\n" +
  "float32[] ranges\nfloat32[] intensities\n" + HEADER;
const ODOMETRY =
  "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n" +
  "geometry_msgs/TwistWithCovariance twist\n" + HEADER +
  dep("geometry_msgs/PoseWithCovariance", "geometry_msgs/Pose pose\nfloat64[36] covariance\n") +
  dep("geometry_msgs/Pose", "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n") +
  dep("geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n") + QUATERNION +
  dep("geometry_msgs/TwistWithCovariance", "geometry_msgs/Twist twist\nfloat64[36] covariance\n") +
  dep("geometry_msgs/Twist", "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n") + VECTOR3;
const TF =
  "geometry_msgs/TransformStamped[] transforms\n" +
  dep("geometry_msgs/TransformStamped",
      "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n") +
  dep("geometry_msgs/Transform", "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n") +
  VECTOR3 + QUATERNION + HEADER;
const STRING = "string data\n";

const SCANS = 120;
const BEAMS = 541;
const T0 = 1700000000n;

function stampOf(i) {
  return { sec: Number(T0) + Math.floor(i / 50), nanosec: (i % 50) * 20000000 };
}
function nsOf(i) {
  const s = stampOf(i);
  return BigInt(s.sec) * 1000000000n + BigInt(s.nanosec);
}

// What each fixture is: @mcap/core writer options, and which pose stream it carries.
const FIXTURES = {
  "indexed-none.mcap": { options: {}, poses: "odom" },
  "indexed-zstd.mcap": {
    options: { compressChunk: (d) => ({ compression: "zstd", compressedData: zstd.compress(d) }) },
    poses: "odom",
  },
  "indexed-lz4.mcap": {
    options: { compressChunk: (d) => ({ compression: "lz4", compressedData: lz4.compress(d) }) },
    poses: "odom",
  },
  "unindexed-zstd.mcap": {
    options: {
      compressChunk: (d) => ({ compression: "zstd", compressedData: zstd.compress(d) }),
      useChunkIndex: false, useMessageIndex: false, useStatistics: false, useSummaryOffsets: false,
      repeatSchemas: false, repeatChannels: false,
    },
    poses: "odom",
  },
  "no-chunks.mcap": { options: { useChunks: false }, poses: "odom" },
  "tf-small-chunks.mcap": {
    options: { chunkSize: 8 * 1024, compressChunk: (d) => ({ compression: "zstd", compressedData: zstd.compress(d) }) },
    poses: "tf",
  },
};

async function writeFixture(file, fixture) {
  const handle = await fs.open(file, "w");
  const writer = new McapWriter({ writable: new FileHandleWritable(handle), ...fixture.options });
  await writer.start({ profile: "ros2", library: "@mcap/core fixture" });
  const enc = new TextEncoder();
  const schema = async (name, text) => writer.registerSchema({ name, encoding: "ros2msg", data: enc.encode(text) });
  const channel = async (topic, schemaId) =>
    writer.registerChannel({ topic, schemaId, messageEncoding: "cdr", metadata: new Map() });
  const scanCh = await channel("/scan", await schema("sensor_msgs/msg/LaserScan", LASER_SCAN));
  const scanWriter = new MessageWriter(parse(LASER_SCAN, { ros2: true }));
  const strCh = await channel("/diagnostics_text", await schema("std_msgs/msg/String", STRING));
  const strWriter = new MessageWriter(parse(STRING, { ros2: true }));
  let poseCh, poseWriter;
  if (fixture.poses === "odom") {
    poseCh = await channel("/odom", await schema("nav_msgs/msg/Odometry", ODOMETRY));
    poseWriter = new MessageWriter(parse(ODOMETRY, { ros2: true }));
  } else {
    poseCh = await channel("/tf", await schema("tf2_msgs/msg/TFMessage", TF));
    poseWriter = new MessageWriter(parse(TF, { ros2: true }));
  }
  for (let i = 0; i < SCANS; i++) {
    const ranges = new Float32Array(BEAMS);
    for (let k = 0; k < BEAMS; k++) ranges[k] = 1 + 0.001 * i + 0.0001 * k;
    ranges[0] = Infinity;
    const header = { stamp: stampOf(i), frame_id: "laser" };
    const scan = {
      header, angle_min: -2.35619449, angle_max: 2.35619449, angle_increment: 0.00872664626,
      time_increment: 0, scan_time: 0.02, range_min: 0.05, range_max: 20, ranges,
      intensities: new Float32Array(0),
    };
    const yaw = 0.002 * i;
    const q = { x: 0, y: 0, z: Math.sin(yaw / 2), w: Math.cos(yaw / 2) };
    let pose;
    if (fixture.poses === "odom") {
      pose = {
        header: { stamp: stampOf(i), frame_id: "odom" }, child_frame_id: "base_link",
        pose: { pose: { position: { x: 0.01 * i, y: -0.005 * i, z: 0 }, orientation: q }, covariance: new Float64Array(36) },
        twist: { twist: { linear: { x: 0, y: 0, z: 0 }, angular: { x: 0, y: 0, z: 0 } }, covariance: new Float64Array(36) },
      };
    } else {
      pose = {
        transforms: [{
          header: { stamp: stampOf(i), frame_id: "odom" }, child_frame_id: "base_link",
          transform: { translation: { x: 0.01 * i, y: -0.005 * i, z: 0 }, rotation: q },
        }],
      };
    }
    const t = nsOf(i);
    await writer.addMessage({ channelId: poseCh, sequence: i, logTime: t, publishTime: t, data: poseWriter.writeMessage(pose) });
    await writer.addMessage({ channelId: scanCh, sequence: i, logTime: t, publishTime: t, data: scanWriter.writeMessage(scan) });
    if (i % 10 === 0) {
      await writer.addMessage({ channelId: strCh, sequence: i, logTime: t, publishTime: t, data: strWriter.writeMessage({ data: "ok" }) });
    }
  }
  await writer.end();
  await handle.close();
}

async function read(file) {
  const handle = await fs.open(file, "r");
  const reader = await McapIndexedReader.Initialize({
    readable: new FileHandleReadable(handle),
    decompressHandlers: {
      zstd: (buf, size) => zstd.decompress(buf, Number(size)),
      lz4: (buf) => lz4.decompress(buf),
    },
  });
  const readers = new Map();
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    const text = new TextDecoder().decode(schema.data);
    readers.set(id, { topic: ch.topic, type: schema.name, reader: new MessageReader(parse(text, { ros2: true })) });
  }
  const out = [];
  for await (const m of reader.readMessages()) {
    const r = readers.get(m.channelId);
    const msg = r.reader.readMessage(m.data);
    if (r.type === "sensor_msgs/msg/LaserScan") {
      out.push(`scan ${m.logTime} ${msg.header.stamp.sec} ${msg.header.stamp.nanosec} ${msg.ranges.length} ` +
               Array.from(msg.ranges, (x) => x.toPrecision(9)).join(" "));
    } else if (r.topic === "/lms100/telegram") {
      out.push(`telegram ${m.logTime} ${Buffer.from(msg.data).toString("hex")}`);
    } else if (r.type === "nav_msgs/msg/Odometry") {
      const p = msg.pose.pose;
      out.push(`${r.topic.slice(1)} ${msg.header.stamp.sec} ${msg.header.stamp.nanosec} ${p.position.x} ${p.position.y} ` +
               `${p.orientation.z} ${p.orientation.w}`);
    }
  }
  await handle.close();
  return out.join("\n") + "\n";
}

async function main() {
  await zstd.isLoaded;
  const [mode, target] = process.argv.slice(2);
  if (mode === "write") {
    for (const [name, f] of Object.entries(FIXTURES)) await writeFixture(path.join(target, name), f);
  } else if (mode === "read") {
    process.stdout.write(await read(target));
  } else {
    throw new Error("usage: mcap_interop.cjs write DIR | read FILE");
  }
}
main().catch((e) => {
  console.error(e && e.stack ? e.stack : String(e));
  process.exit(1);
});
