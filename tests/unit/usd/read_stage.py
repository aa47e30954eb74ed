"""Reads a .usda through Pixar's USD (usd-core) for the tests: runs its validators (what
usdchecker runs; UsdUtils.ComplianceChecker's successor) and
prints, as JSON, what the stage says: metadata, the skeleton's joints and rest/bind transforms,
each animation's local joint transforms per time code (through UsdSkel's own query), and each
mesh's points (per time code when time-sampled), skinning primvars and, for skinned meshes, the
points UsdSkel skins (and blends, for blend shapes) at five time codes spread over the clip.
    python read_stage.py STAGE.usda > facts.json
"""
import json
import sys

from pxr import Usd, UsdGeom, UsdSkel, UsdValidation


def spread(times, count=5):
    """About `count` time codes spread over `times`, first and last included."""
    times = list(times)
    if len(times) <= count:
        return times
    return sorted({times[round(k * (len(times) - 1) / (count - 1))] for k in range(count)})


def rows(m):
    return [[m[r][c] for c in range(4)] for r in range(4)]


def main(path):
    stage = Usd.Stage.Open(path)
    validators = UsdValidation.ValidationRegistry().GetOrLoadAllValidators()
    found = UsdValidation.ValidationContext(validators).Validate(stage)
    issues = [(e.GetType(), e.GetName(), e.GetErrorAsString()) for e in found if not e.HasNoError()]
    out = {
        "validators": sorted(v.GetMetadata().name for v in validators),
        "errors": [f"{name}: {text}" for kind, name, text in issues if kind == UsdValidation.ValidationErrorType.Error],
        "warnings": [f"{name}: {text}" for kind, name, text in issues if kind != UsdValidation.ValidationErrorType.Error],
        "upAxis": UsdGeom.GetStageUpAxis(stage),
        "metersPerUnit": UsdGeom.GetStageMetersPerUnit(stage),
        "timeCodesPerSecond": stage.GetTimeCodesPerSecond(),
        "startTimeCode": stage.GetStartTimeCode(),
        "endTimeCode": stage.GetEndTimeCode(),
        "skeletons": [],
        "meshes": [],
    }
    cache = UsdSkel.Cache()
    for prim in stage.Traverse():
        if prim.IsA(UsdSkel.Root):
            cache.Populate(UsdSkel.Root(prim), Usd.TraverseInstanceProxies())
    for prim in stage.Traverse():
        if prim.IsA(UsdSkel.Skeleton):
            skel = UsdSkel.Skeleton(prim)
            query = cache.GetSkelQuery(skel)
            entry = {
                "path": str(prim.GetPath()),
                "valid": bool(query),
                "joints": list(skel.GetJointsAttr().Get()),
                "jointNames": list(skel.GetJointNamesAttr().Get() or []),
                "rest": [rows(m) for m in skel.GetRestTransformsAttr().Get()],
                "bind": [rows(m) for m in skel.GetBindTransformsAttr().Get()],
                "animation": None,
            }
            anim_query = query.GetAnimQuery()
            if anim_query:
                times = anim_query.GetJointTransformTimeSamples() or [Usd.TimeCode.Default().GetValue()]
                entry["animation"] = {
                    "path": str(anim_query.GetPrim().GetPath()),
                    "times": list(times),
                    "local": [[rows(m) for m in query.ComputeJointLocalTransforms(Usd.TimeCode(t))] for t in times],
                }
            out["skeletons"].append(entry)
        elif prim.IsA(UsdGeom.Mesh):
            mesh = UsdGeom.Mesh(prim)
            points = mesh.GetPointsAttr()
            times = points.GetTimeSamples()
            binding = UsdSkel.BindingAPI(prim)
            indices = binding.GetJointIndicesPrimvar()
            weights = binding.GetJointWeightsPrimvar()
            skinned = None
            skinning = cache.GetSkinningQuery(prim) if binding.GetSkeletonRel().GetTargets() else None
            if skinning and skinning.HasJointInfluences():
                skel_query = cache.GetSkelQuery(UsdSkel.Skeleton(stage.GetPrimAtPath(binding.GetSkeletonRel().GetTargets()[0])))
                skinned = []
                for t in spread(skel_query.GetAnimQuery().GetJointTransformTimeSamples() if skel_query.GetAnimQuery() else [0]):
                    p = points.Get()
                    skinning.ComputeSkinnedPoints(skel_query.ComputeSkinningTransforms(Usd.TimeCode(t)), p, Usd.TimeCode(t))
                    skinned.append({"time": t, "points": [list(v) for v in p]})
            blended = None
            shapes = UsdSkel.BlendShapeQuery(binding)
            if shapes.GetNumBlendShapes() > 0 and skinning:
                anim = cache.GetSkelQuery(UsdSkel.Skeleton(stage.GetPrimAtPath(binding.GetSkeletonRel().GetTargets()[0]))).GetAnimQuery()
                blended = []
                for t in spread(anim.GetBlendShapeWeightTimeSamples() if anim else []):
                    shape_weights = skinning.GetBlendShapeMapper().Remap(anim.ComputeBlendShapeWeights(Usd.TimeCode(t)))
                    sub_weights, shape_indices, sub_indices = shapes.ComputeSubShapeWeights(shape_weights)
                    p = points.Get()
                    shapes.ComputeDeformedPoints(sub_weights, shape_indices, sub_indices, shapes.ComputeBlendShapePointIndices(),
                                                 shapes.ComputeSubShapePointOffsets(), p)
                    blended.append({"time": t, "points": [list(v) for v in p]})
            out["meshes"].append({
                "blendedPoints": blended,
                "skinnedPoints": skinned,
                "path": str(prim.GetPath()),
                "times": list(times),
                "points": [[list(p) for p in points.Get(t)] for t in times] if times else [[list(p) for p in points.Get()]],
                "faceVertexIndices": list(mesh.GetFaceVertexIndicesAttr().Get()),
                "jointIndices": list(indices.Get()) if indices and indices.HasValue() else None,
                "jointWeights": list(weights.Get()) if weights and weights.HasValue() else None,
                "normalTimes": list(mesh.GetNormalsAttr().GetTimeSamples()),
            })
    json.dump(out, sys.stdout)


main(sys.argv[1])
