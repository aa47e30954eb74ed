"""Authors USD stages with Pixar's usd-core for the import tests, as a DCC would (not as Rigless
writes them), and prints as JSON what UsdSkel / UsdGeom compute from them: world joint transforms
and skinned points per time code, and world points of a point cache.
    python write_stages.py OUT_DIR > facts.json
Stages written (each also as .usdc and .usdz):
  skel.usda   Blender-like: Z up, centimetres, 24 time codes per second from 1001, a SkelRoot under
              a translated and turned Xform, five joints whose skel:joints order the mesh remaps,
              a quad mesh with three influences per point, a geomBindTransform and a sparse blend shape.
  cache.usda  Houdini-like: Y up, metres, a quad mesh with time-sampled points under a moved Xform.
  shot.usda   composed (also packaged as shot.usdz, which carries its layers): a sublayer
              (layout.usda) moves /World; the character (skeleton, skinned mesh) is a reference
              to char.usda, its SkelAnimation a payload from anim.usda.
  moving.usda the character with a time-sampled translate and rotateY on its SkelRoot, at 48 time
              codes per second and 24 frames per second (samples every second time code), and a
              second SkelRoot with its own Skeleton; a point cache under a moving Xform.
"""
import json
import math
import os
import sys

from pxr import Gf, Sdf, Usd, UsdGeom, UsdSkel, UsdUtils, Vt

FIRST, LAST = 1001, 1024
JOINTS = ["hips", "hips/spine", "hips/spine/head", "hips/thigh_L", "hips/thigh_L/shin_L"]
NAMES = ["Hips", "Spine", "Head", "LeftUpLeg", "LeftLeg"]
OFFSETS = [(0, 0, 95), (0, 2, 12), (0, 0, 40), (9, 0, -5), (0, 1, -45)]  # cm, Z up


def rows(m):
    return [[m[r][c] for c in range(4)] for r in range(4)]


def quad_grid(nx, ny, size, z0, z1):
    points, counts, indices = [], [], []
    for j in range(ny + 1):
        for i in range(nx + 1):
            points.append(Gf.Vec3f(size * (i / nx - 0.5), 3.0 * math.sin(i), z0 + (z1 - z0) * j / ny))
    for j in range(ny):
        for i in range(nx):
            a = j * (nx + 1) + i
            counts.append(4)
            indices += [a, a + 1, a + nx + 2, a + nx + 1]
    return points, counts, indices


def z_up_cm(stage, tcps=24, step=1):
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, 0.01)
    stage.SetTimeCodesPerSecond(tcps)
    if step != 1:
        stage.SetFramesPerSecond(tcps / step)
    stage.SetStartTimeCode(FIRST)
    stage.SetEndTimeCode(FIRST + step * (LAST - FIRST))


def write_skel(path):
    stage = Usd.Stage.CreateNew(path)
    z_up_cm(stage)
    world = UsdGeom.Xform.Define(stage, "/World")
    world.AddTranslateOp().Set(Gf.Vec3d(30, -20, 0))
    world.AddRotateZOp().Set(35.0)
    stage.SetDefaultPrim(world.GetPrim())
    write_character(stage, "/World/Char")
    stage.Save()


def write_character(stage, at, anim_at=None, step=1):
    """The character under `at` (a SkelRoot): Skel, Skel/Anim (or at anim_at), Body; samples every `step` codes."""
    root = UsdSkel.Root.Define(stage, at)
    skel = UsdSkel.Skeleton.Define(stage, at + "/Skel")
    skel.CreateJointsAttr(JOINTS)
    skel.CreateJointNamesAttr(NAMES)
    rest = [Gf.Matrix4d().SetTranslate(Gf.Vec3d(*o)) for o in OFFSETS]
    rest[3] = Gf.Matrix4d().SetRotate(Gf.Rotation(Gf.Vec3d(0, 1, 0), 10)) * rest[3]
    skel.CreateRestTransformsAttr(rest)
    topo = UsdSkel.Topology(JOINTS)
    bind = UsdSkel.ConcatJointTransforms(topo, Vt.Matrix4dArray(rest))
    skel.CreateBindTransformsAttr(bind)
    anim = UsdSkel.Animation.Define(stage, anim_at or at + "/Skel/Anim")
    anim.CreateJointsAttr(JOINTS)
    anim.CreateBlendShapesAttr(["smile"])
    t_attr, r_attr, s_attr = anim.CreateTranslationsAttr(), anim.CreateRotationsAttr(), anim.CreateScalesAttr()
    w_attr = anim.CreateBlendShapeWeightsAttr()
    for t in range(FIRST, LAST + 1):
        k = t - FIRST
        trans = [Gf.Vec3f(*o) for o in OFFSETS]
        trans[0] = Gf.Vec3f(1.5 * k, 0.3 * math.sin(k), 95 + 2 * math.cos(0.5 * k))
        rots = [Gf.Quatf(Gf.Rotation(Gf.Vec3d(a, 1, 0.5 * a).GetNormalized(), 4.0 * k * (a + 1)).GetQuat()) for a in range(5)]
        code = FIRST + step * k
        t_attr.Set(trans, code)
        r_attr.Set(rots, code)
        s_attr.Set([Gf.Vec3h(1, 1, 1)] * 5, code)
        w_attr.Set([k / (LAST - FIRST)], code)
    binding = UsdSkel.BindingAPI.Apply(skel.GetPrim())
    binding.CreateAnimationSourceRel().SetTargets([anim.GetPath()])
    UsdSkel.BindingAPI.Apply(root.GetPrim())

    mesh = UsdGeom.Mesh.Define(stage, at + "/Body")
    points, counts, indices = quad_grid(4, 6, 30, 20, 150)
    mesh.CreatePointsAttr(points)
    mesh.CreateFaceVertexCountsAttr(counts)
    mesh.CreateFaceVertexIndicesAttr(indices)
    mb = UsdSkel.BindingAPI.Apply(mesh.GetPrim())
    mb.CreateSkeletonRel().SetTargets([skel.GetPath()])
    # The mesh's own joint order: reversed (skel:joints), three influences per point.
    mb.CreateJointsAttr(list(reversed(JOINTS)))
    ji, jw = [], []
    for v, p in enumerate(points):
        h = (p[2] - 20) / 130
        near = min(4, int(h * 4.999))
        ji += [4 - near, 4 - (near + 1) % 5, 4 - (near + 2) % 5]
        jw += [0.6, 0.3, 0.1]
    mb.CreateJointIndicesPrimvar(False, 3).Set(ji)
    mb.CreateJointWeightsPrimvar(False, 3).Set(jw)
    mb.CreateGeomBindTransformAttr(Gf.Matrix4d().SetTranslate(Gf.Vec3d(0, 1.5, 0)))
    mb.CreateBlendShapesAttr(["smile"])
    shape = UsdSkel.BlendShape.Define(stage, at + "/Body/smile")
    shape.CreateOffsetsAttr([Gf.Vec3f(0, 2, 1), Gf.Vec3f(1, 0, 0)])
    shape.CreatePointIndicesAttr([3, 7])
    mb.CreateBlendShapeTargetsRel().SetTargets([shape.GetPath()])
    return root


def write_shot(out_dir):
    """shot.usda: layout.usda as a sublayer, the character referenced, its animation a payload."""
    layout = Usd.Stage.CreateNew(os.path.join(out_dir, "layout.usda"))
    world = UsdGeom.Xform.Define(layout, "/World")
    world.AddTranslateOp().Set(Gf.Vec3d(30, -20, 0))
    world.AddRotateZOp().Set(35.0)
    layout.Save()
    char = Usd.Stage.CreateNew(os.path.join(out_dir, "char.usda"))
    z_up_cm(char)
    write_character(char, "/Char")
    char.RemovePrim("/Char/Skel/Anim")
    UsdSkel.BindingAPI(char.GetPrimAtPath("/Char/Skel")).CreateAnimationSourceRel().SetTargets([Sdf.Path("/Char/Anim")])
    char.SetDefaultPrim(char.GetPrimAtPath("/Char"))
    char.Save()
    anim = Usd.Stage.CreateNew(os.path.join(out_dir, "anim.usda"))
    z_up_cm(anim)
    write_character(anim, "/Tmp", anim_at="/Anim")
    anim.RemovePrim("/Tmp")
    anim.SetDefaultPrim(anim.GetPrimAtPath("/Anim"))
    anim.Save()
    path = os.path.join(out_dir, "shot.usda")
    shot = Usd.Stage.CreateNew(path)
    z_up_cm(shot)
    shot.GetRootLayer().subLayerPaths.append("./layout.usda")
    over = shot.OverridePrim("/World")
    shot.SetDefaultPrim(over)
    ch = shot.DefinePrim("/World/Char", "SkelRoot")
    ch.GetReferences().AddReference("./char.usda", "/Char")
    shot.DefinePrim("/World/Char/Anim", "SkelAnimation").GetPayloads().AddPayload("./anim.usda", "/Anim")
    shot.Save()
    UsdUtils.CreateNewUsdzPackage(Sdf.AssetPath(path), os.path.join(out_dir, "shot.usdz"))
    return path


def write_moving(path):
    """A walking character whose SkelRoot also moves, 48 codes/s at 24 fps; a second character; a moving cache."""
    stage = Usd.Stage.CreateNew(path)
    z_up_cm(stage, tcps=48, step=2)
    world = UsdGeom.Xform.Define(stage, "/World")
    stage.SetDefaultPrim(world.GetPrim())
    root = write_character(stage, "/World/Char", step=2)
    xf = UsdGeom.Xformable(root.GetPrim())
    move, turn = xf.AddTranslateOp(), xf.AddRotateZOp()
    for k in range(LAST - FIRST + 1):
        move.Set(Gf.Vec3d(3.0 * k, 40 * math.sin(0.2 * k), 0), FIRST + 2 * k)
        turn.Set(5.0 * k, FIRST + 2 * k)
    other = write_character(stage, "/World/Other", step=2)
    UsdGeom.Xformable(other.GetPrim()).AddTranslateOp().Set(Gf.Vec3d(200, 0, 0))
    geo = UsdGeom.Xform.Define(stage, "/World/Geo")
    slide = geo.AddTranslateOp()
    cloth = UsdGeom.Mesh.Define(stage, "/World/Geo/Cloth")
    base, counts, indices = quad_grid(3, 3, 50, 0, 50)
    cloth.CreateFaceVertexCountsAttr(counts)
    cloth.CreateFaceVertexIndicesAttr(indices)
    pts = cloth.CreatePointsAttr()
    for k in range(10):
        slide.Set(Gf.Vec3d(0, 10.0 * k, 2.0 * k * k), FIRST + 2 * k)
        pts.Set([Gf.Vec3f(p[0], p[1] + k * 0.5, p[2]) for p in base], FIRST + 2 * k)
    stage.Save()


def write_cache(path):
    stage = Usd.Stage.CreateNew(path)
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y)
    UsdGeom.SetStageMetersPerUnit(stage, 1.0)
    stage.SetTimeCodesPerSecond(24)
    stage.SetStartTimeCode(FIRST)
    stage.SetEndTimeCode(FIRST + 9)
    geo = UsdGeom.Xform.Define(stage, "/geo")
    geo.AddTranslateOp().Set(Gf.Vec3d(0.5, 0, -0.25))
    stage.SetDefaultPrim(geo.GetPrim())
    mesh = UsdGeom.Mesh.Define(stage, "/geo/cloth")
    base, counts, indices = quad_grid(5, 5, 1.0, 0.0, 1.0)
    mesh.CreateFaceVertexCountsAttr(counts)
    mesh.CreateFaceVertexIndicesAttr(indices)
    attr = mesh.CreatePointsAttr()
    for t in range(FIRST, FIRST + 10):
        k = t - FIRST
        attr.Set([Gf.Vec3f(p[0], p[1] + 0.01 * k * p[2] * p[2], p[2] + 0.02 * math.sin(k + p[0])) for p in base], t)
    stage.Save()


def skel_facts(path, anim_path="/World/Char/Skel/Anim", step=1):
    stage = Usd.Stage.Open(path)
    cache = UsdSkel.Cache()
    root = UsdSkel.Root(stage.GetPrimAtPath("/World/Char"))
    cache.Populate(root, Usd.PrimDefaultPredicate)
    skel = UsdSkel.Skeleton(stage.GetPrimAtPath("/World/Char/Skel"))
    query = cache.GetSkelQuery(skel)
    mesh_prim = stage.GetPrimAtPath("/World/Char/Body")
    skinning = cache.GetSkinningQuery(mesh_prim)
    points = UsdGeom.Mesh(mesh_prim).GetPointsAttr().Get()
    out = {"joints": list(query.GetJointOrder()), "names": NAMES, "times": [], "world": [], "skinned": []}
    for t in range(FIRST, FIRST + step * (LAST - FIRST) + 1, step):
        xf = UsdGeom.XformCache(t)
        skel_world = xf.GetLocalToWorldTransform(skel.GetPrim())
        out["times"].append(t)
        out["world"].append([rows(m) for m in query.ComputeJointWorldTransforms(xf)])
        skinned = Vt.Vec3fArray(points)
        skinning.ComputeSkinnedPoints(query.ComputeSkinningTransforms(t), skinned, t)
        out["skinned"].append([list(skel_world.Transform(Gf.Vec3d(p))) for p in skinned])
    xf = UsdGeom.XformCache(FIRST)
    skel_world = xf.GetLocalToWorldTransform(skel.GetPrim())
    geom_bind = skinning.GetGeomBindTransform()
    to_world = geom_bind * skel_world
    out["bindPoints"] = [list(to_world.Transform(Gf.Vec3d(p))) for p in points]
    offsets = UsdSkel.BlendShape(stage.GetPrimAtPath("/World/Char/Body/smile")).GetOffsetsAttr().Get()
    out["smile"] = {"indices": [3, 7], "offsets": [list(to_world.TransformDir(Gf.Vec3d(o))) for o in offsets]}
    out["smileWeights"] = [w[0] for w in (UsdSkel.Animation(stage.GetPrimAtPath(anim_path)).GetBlendShapeWeightsAttr().Get(t) for t in out["times"])]
    out["fps"] = stage.GetFramesPerSecond()
    out["timeCodesPerSecond"] = stage.GetTimeCodesPerSecond()
    out["triangles"] = 2 * len(UsdGeom.Mesh(mesh_prim).GetFaceVertexCountsAttr().Get())
    return out


def cache_facts(path, at="/geo/cloth"):
    stage = Usd.Stage.Open(path)
    prim = stage.GetPrimAtPath(at)
    attr = UsdGeom.Mesh(prim).GetPointsAttr()
    out = {"times": list(attr.GetTimeSamples()), "points": []}
    for t in out["times"]:
        m = UsdGeom.XformCache(t).GetLocalToWorldTransform(prim)
        out["points"].append([list(m.Transform(Gf.Vec3d(p))) for p in attr.Get(t)])
    return out


def variants(base):
    """base.usda written; base.usdc (crate) and base.usdz (package) of the same stage."""
    stem = base[: -len(".usda")]
    Usd.Stage.Open(base).Export(stem + ".usdc")
    UsdUtils.CreateNewUsdzPackage(Sdf.AssetPath(stem + ".usdc"), stem + ".usdz")


def main(out_dir):
    skel, cache = os.path.join(out_dir, "skel.usda"), os.path.join(out_dir, "cache.usda")
    write_skel(skel)
    write_cache(cache)
    variants(skel)
    variants(cache)
    shot = write_shot(out_dir)
    moving = os.path.join(out_dir, "moving.usda")
    write_moving(moving)
    variants(moving)
    json.dump({"skel": skel_facts(skel), "cache": cache_facts(cache), "shot": skel_facts(shot, "/World/Char/Anim"),
               "moving": skel_facts(moving, step=2), "movingCache": cache_facts(moving, "/World/Geo/Cloth")}, sys.stdout)


if __name__ == "__main__":
    main(sys.argv[1])
