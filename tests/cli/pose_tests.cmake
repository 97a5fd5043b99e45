# glint pose: end-to-end runs. Expected triangle counts come from the assets' index
# accessor counts (count / 3, summed over mesh nodes); key ranges from their samplers.
# Paths: ${GLINT_SHARED_ASSETS} directly, outputs relative to the run's scratch directory
# (run_cli.cmake's @ASSETS@/@OUT@ substitution is a no-op under CMake's old CMP0053
# rules in script mode).

glint_cli_test(NAME pose_simpleskin NEEDS_ASSETS
  ARGS pose ${GLINT_SHARED_ASSETS}/SimpleSkin/glTF/SimpleSkin.gltf --time 1 --out skin.obj
  REGEX "animation: 0" "time: 1 s" "triangles: 8\n" "bounds: \\[-1 0 0\\] \\.\\. \\[0\\.5 1\\.5 0\\]"
  OUTPUT_FILES skin.obj)

glint_cli_test(NAME pose_cesiumman_glb NEEDS_ASSETS
  ARGS pose ${GLINT_SHARED_ASSETS}/CesiumMan/glTF-Binary/CesiumMan.glb --time 0.8 --out man.obj
  REGEX "triangles: 4672\n" "time: 0\\.8 s"
  FAIL_REGEX "warning"
  OUTPUT_FILES man.obj)

glint_cli_test(NAME pose_rest NEEDS_ASSETS
  ARGS pose ${GLINT_SHARED_ASSETS}/BoxAnimated/glTF/BoxAnimated.gltf --animation none --out box.obj
  REGEX "animation: none \\(rest pose\\)" "triangles: 254\n"
  OUTPUT_FILES box.obj)

# SimpleMorph's keys run from 0 s to 4 s.
glint_cli_test(NAME pose_clamp NEEDS_ASSETS
  ARGS pose ${GLINT_SHARED_ASSETS}/SimpleMorph/glTF/SimpleMorph.gltf --time 100 --out m.obj
  REGEX "time: 4 s \\(requested 100 s, clamped\\)" "triangles: 1\n")

glint_cli_test(NAME pose_loop NEEDS_ASSETS
  ARGS pose ${GLINT_SHARED_ASSETS}/SimpleMorph/glTF/SimpleMorph.gltf --time 5 --loop --out m.obj
  REGEX "time: 1 s \\(requested 5 s, wrapped\\)")

glint_cli_test(NAME pose_animation_by_name NEEDS_ASSETS
  ARGS pose ${GLINT_SHARED_ASSETS}/InterpolationTest/glTF/InterpolationTest.gltf
       --animation "CubicSpline Rotation" --time 0.5 --out i.obj
  REGEX "animation: 4 'CubicSpline Rotation'" "triangles: 110\n")

glint_cli_test(NAME pose_animation_by_index NEEDS_ASSETS
  ARGS pose ${GLINT_SHARED_ASSETS}/InterpolationTest/glTF/InterpolationTest.gltf --animation 8
       --out i.obj
  REGEX "animation: 8 'Linear Translation'")

glint_cli_test(NAME pose_unknown_animation NEEDS_ASSETS EXPECT_EXIT 3
  ARGS pose ${GLINT_SHARED_ASSETS}/SimpleSkin/glTF/SimpleSkin.gltf --animation walk --out x.obj
  REGEX "no animation 'walk'")

glint_cli_test(NAME pose_bad_scene NEEDS_ASSETS EXPECT_EXIT 3
  ARGS pose ${GLINT_SHARED_ASSETS}/SimpleSkin/glTF/SimpleSkin.gltf --scene 4 --out x.obj
  REGEX "--scene 4")

glint_cli_test(NAME pose_missing_file EXPECT_EXIT 2
  ARGS pose does_not_exist.gltf --out x.obj
  REGEX "does_not_exist\\.gltf")

glint_cli_test(NAME pose_missing_out NEEDS_ASSETS EXPECT_EXIT 3
  ARGS pose ${GLINT_SHARED_ASSETS}/SimpleSkin/glTF/SimpleSkin.gltf
  REGEX "--out")

glint_cli_test(NAME pose_unwritable_out NEEDS_ASSETS EXPECT_EXIT 2
  ARGS pose ${GLINT_SHARED_ASSETS}/SimpleSkin/glTF/SimpleSkin.gltf --out no/such/dir/x.obj
  REGEX "cannot open for writing")

glint_cli_test(NAME pose_help
  ARGS pose --help
  REGEX "--animation" "--loop" "Exit status")

glint_cli_test(NAME pose_scene_index NEEDS_ASSETS
  ARGS pose ${GLINT_SHARED_ASSETS}/RiggedFigure/glTF-Binary/RiggedFigure.glb --scene 0
       --time -2 --out fig.obj
  REGEX "scene: 0" "time: 0 s \\(requested -2 s, clamped\\)" "triangles: 256\n"
  OUTPUT_FILES fig.obj)
