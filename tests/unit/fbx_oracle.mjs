// Facts read straight from FBX bytes, independently of ufbx, for the FBX tests to compare with:
// the bone names (Model objects of type LimbNode), the animation stacks' names and time spans,
// and the scene's frame rate (GlobalSettings TimeMode). Binary (7.x) and ASCII (6.1 and 7.x).

const KTIME_PER_SECOND = 46186158000;
// FBX TimeMode enum -> frames per second (FbxTime::EMode).
const TIME_MODE_FPS = { 1: 120, 2: 100, 3: 60, 4: 50, 5: 48, 6: 30, 7: 30, 8: 29.97, 9: 29.97, 10: 25, 11: 24, 12: 1000, 13: 23.976 };

const latin1 = (bytes) => Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength).toString('latin1');
export const isBinaryFbx = (bytes) => latin1(bytes.subarray(0, 18)) === 'Kaydara FBX Binary';

// Binary property list after a property name: strings 'S' <u32 length> <bytes>, then one value.
function binaryValueAfter(text, bytes, at) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  let p = at;
  while (text[p] === 'S') p += 5 + view.getUint32(p + 1, true);
  if (text[p] === 'L') return Number(view.getBigInt64(p + 1, true));
  if (text[p] === 'I') return view.getInt32(p + 1, true);
  if (text[p] === 'D') return view.getFloat64(p + 1, true);
  return undefined;
}

// Every value of the property `name` after `from` (binary and ASCII forms).
function propertyValues(bytes, name, from = 0) {
  const text = latin1(bytes);
  const values = [];
  if (isBinaryFbx(bytes)) {
    const key = `S${String.fromCharCode(name.length, 0, 0, 0)}${name}`;
    for (let i = text.indexOf(key, from); i >= 0; i = text.indexOf(key, i + 1)) values.push(binaryValueAfter(text, bytes, i + key.length));
  } else {
    const re = new RegExp(`"${name}"(?:,\\s*"[^"]*")*,\\s*(-?[0-9.eE+-]+)`, 'g');
    re.lastIndex = from;
    for (let m; (m = re.exec(text)); ) values.push(Number(m[1]));
  }
  return values;
}

/** Names of the Model objects of type LimbNode, in file order. */
export function fbxBoneNames(bytes) {
  const text = latin1(bytes);
  const names = [];
  if (isBinaryFbx(bytes)) {
    // eslint-disable-next-line no-control-regex -- binary FBX records are matched byte for byte
    const re = /([\x20-\x7e]+)\x00\x01ModelS\x08\x00\x00\x00LimbNode/g;
    for (let m; (m = re.exec(text)); ) names.push(m[1]);
  } else {
    const re = /Model:\s*(?:-?\d+,\s*)?"Model::([^"]*)",\s*"LimbNode"/g;
    for (let m; (m = re.exec(text)); ) names.push(m[1]);
  }
  return names;
}

/** The scene's frame rate from GlobalSettings' TimeMode (CustomFrameRate for mode 14), or 6.1's FrameRate. */
export function fbxFrameRate(bytes) {
  const mode = propertyValues(bytes, 'TimeMode').at(-1);
  if (mode === undefined) return Number(latin1(bytes).match(/FrameRate:\s*"([0-9.]+)"/)?.[1]);
  if (mode === 14) return propertyValues(bytes, 'CustomFrameRate').at(-1);
  return TIME_MODE_FPS[mode];
}

/** [{ name, seconds }] per animation stack (7.x) or take (6.1): its stop minus start time. */
export function fbxStacks(bytes) {
  const text = latin1(bytes);
  const stacks = [];
  if (isBinaryFbx(bytes)) {
    // eslint-disable-next-line no-control-regex -- binary FBX records are matched byte for byte
    const re = /([\x20-\x7e]+)\x00\x01AnimStack/g;
    const found = [];
    for (let m; (m = re.exec(text)); ) found.push({ name: m[1], at: m.index });
    found.forEach(({ name, at }, k) => {
      const end = k + 1 < found.length ? found[k + 1].at : text.length;
      const value = (prop) => {
        const i = text.slice(at, end).indexOf(`S${String.fromCharCode(prop.length, 0, 0, 0)}${prop}`);
        return i < 0 ? 0 : binaryValueAfter(text, bytes, at + i + prop.length + 5);
      };
      stacks.push({ name, seconds: (value('LocalStop') - value('LocalStart')) / KTIME_PER_SECOND });
    });
    return stacks;
  }
  const takes = /Take:\s*"([^"]*)"\s*\{[^}]*?LocalTime:\s*(-?\d+),\s*(-?\d+)/g;
  const stackRe = /AnimationStack:\s*-?\d+,\s*"AnimStack::([^"]*)"[^{]*\{([\s\S]*?)\n\t\}/g;
  for (let m; (m = stackRe.exec(text)); ) {
    const prop = (p) => Number((m[2].match(new RegExp(`"${p}",\\s*"KTime",\\s*"Time",\\s*"",\\s*(-?\\d+)`)) ?? [0, 0])[1]);
    stacks.push({ name: m[1], seconds: (prop('LocalStop') - prop('LocalStart')) / KTIME_PER_SECOND });
  }
  if (stacks.length) return stacks;
  for (let m; (m = takes.exec(text)); ) stacks.push({ name: m[1], seconds: (Number(m[3]) - Number(m[2])) / KTIME_PER_SECOND });
  return stacks;
}
