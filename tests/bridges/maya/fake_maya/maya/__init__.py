"""A stand-in for Maya's `maya` package, for the bridge's tests only (Maya cannot run here).

It models the little the bridge touches: one scene of named DAG nodes (a mesh transform with its
shape, the joints cmds.joint makes, skinClusters), the active selection, and the function sets the
bridge calls, and it records every call in `maya._scene.calls` so the tests can check what the
bridge asked of Maya (how many setWeights calls, with which arrays). It is not Maya: it checks the
arguments the real API would reject (types, lengths, unknown nodes) but computes no deformation.
"""
