# glint thumb / turntable / diff: one end-to-end run each on a shared asset, plus the
# documented exit statuses in --help. The detailed behaviour (batches with broken files,
# resumability, shards, framing, metrics) is tested in tests/unit/{thumb,turntable,diff}_test.cpp.

glint_cli_test(NAME thumb_help ARGS thumb --help
  REGEX "Exit status: 0 every input rendered or skipped" "4 some inputs failed" "--shard")
glint_cli_test(NAME turntable_help ARGS turntable --help
  REGEX "Exit status: 0 all frames written" "4 some frames failed")
glint_cli_test(NAME diff_help ARGS diff --help
  REGEX "Exit status: 0 no change" "1 changed" "5 beyond --warn only" "2 error")

glint_cli_test(NAME thumb_duck NEEDS_ASSETS
  ARGS thumb ${GLINT_SHARED_ASSETS}/Duck/glTF-Binary/Duck.glb -o duck.png --size 64 --spp 4
  REGEX "1 rendered, 0 skipped, 0 failed"
  OUTPUT_FILES duck.png)
glint_cli_test(NAME thumb_missing_input EXPECT_EXIT 2
  ARGS thumb no_such_asset.glb -o out)
glint_cli_test(NAME thumb_bad_shard EXPECT_EXIT 3
  ARGS thumb no_such_asset.glb -o out --shard 2/2)
glint_cli_test(NAME turntable_box NEEDS_ASSETS
  ARGS turntable ${GLINT_SHARED_ASSETS}/BoxAnimated/glTF-Binary/BoxAnimated.glb -o tt
       --frames 4 --size 32 --spp 2 --animate
  REGEX "4 frame\\(s\\) rendered, 0 failed"
  OUTPUT_FILES tt/frame_0000.png tt/frame_0003.png tt/contact_sheet.png tt/turntable.gif)
glint_cli_test(NAME diff_duck_same NEEDS_ASSETS
  ARGS diff ${GLINT_SHARED_ASSETS}/Duck/glTF/Duck.gltf ${GLINT_SHARED_ASSETS}/Duck/glTF-Binary/Duck.glb
       --size 32 --spp 2 -o d
  REGEX "verdict: unchanged \\(exit 0\\)"
  OUTPUT_FILES d/front_triptych.png d/top_heatmap.png)
