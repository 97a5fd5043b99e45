// write_pose_obj (include/glint/obj_export.h): the OBJ holds every node and GPU instance
// in world space, normals through the inverse-transpose, counter-clockwise front faces
// also for mirrored instances; an unwritable path is an error, not a crash.
#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "glint/obj_export.h"

namespace glint {
namespace {

struct Obj {
    std::vector<vec3> v, vn;
    std::vector<std::array<int, 3>> f;  // 0-based position indices (v//vn share them)
    std::vector<std::string> groups;
};

Obj read_obj(const std::string& path) {
    Obj o;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream s(line);
        std::string tag;
        s >> tag;
        if (tag == "v" || tag == "vn") {
            vec3 p;
            s >> p.x >> p.y >> p.z;
            (tag == "v" ? o.v : o.vn).push_back(p);
        } else if (tag == "f") {
            std::array<int, 3> tri{};
            for (int& i : tri) {
                std::string corner;
                s >> corner;
                i = std::stoi(corner.substr(0, corner.find('/'))) - 1;
            }
            o.f.push_back(tri);
        } else if (tag == "g") {
            std::string name;
            s >> name;
            o.groups.push_back(name);
        }
    }
    return o;
}

std::string out_path(const std::string& name) {
    std::filesystem::create_directories(GLINT_TEST_OUTPUT_DIR);
    return std::string(GLINT_TEST_OUTPUT_DIR) + "/" + name;
}

// One triangle (normal +Z) drawn by node 0 as is, by node 1 mirrored (scale -1 in x,
// moved to x = 5), and by node 2 through two GPU instances (y = 0 and y = 10).
Scene three_placements() {
    Scene s;
    Mesh m;
    Primitive p;
    p.positions = {vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)};
    p.normals.assign(3, vec3(0, 0, 1));
    p.indices = {0, 1, 2};
    m.primitives.push_back(p);
    s.meshes.push_back(m);
    s.nodes.resize(3);
    for (Node& n : s.nodes) n.mesh = 0;
    s.nodes[1].scale = vec3(-1, 1, 1);
    s.nodes[1].translation = vec3(5, 0, 0);
    s.nodes[2].instances = {mat4(1.0f), mat4(1.0f)};
    s.nodes[2].instances[1][3] = vec4(0, 10, 0, 1);
    s.scenes.push_back({"", {0, 1, 2}});
    return s;
}

TEST(PoseObj, EveryPlacementInWorldSpaceWithFrontFacesCounterClockwise) {
    const Scene s = three_placements();
    Diagnostics d;
    PoseOptions o;
    const Pose pose = evaluate_pose(s, o, d);
    const std::string path = out_path("pose_obj_three.obj");
    Result<ObjExportStats> stats = write_pose_obj(s, pose, path, d);
    ASSERT_TRUE(stats.ok()) << stats.error().message;
    EXPECT_EQ(stats->triangles, 4u);
    EXPECT_EQ(stats->vertices, 12u);
    const Obj obj = read_obj(path);
    ASSERT_EQ(obj.v.size(), 12u);
    ASSERT_EQ(obj.vn.size(), 12u);
    ASSERT_EQ(obj.f.size(), 4u);
    for (const auto& tri : obj.f) {
        const vec3 a = obj.v[tri[0]], b = obj.v[tri[1]], c = obj.v[tri[2]];
        // The face normal from the winding agrees with the written vertex normal (+Z:
        // a mirror in x keeps the z-normal, and the inverse-transpose of diag(-1,1,1)
        // is itself).
        EXPECT_GT(glm::dot(glm::cross(b - a, c - a), obj.vn[tri[0]]), 0.0f);
        EXPECT_EQ(obj.vn[tri[0]], vec3(0, 0, 1));
    }
    // Mirrored copy: (1,0,0) -> (5 - 1, 0, 0) = (4,0,0).
    bool mirrored = false, instanced = false;
    for (const vec3& p : obj.v) {
        mirrored = mirrored || p == vec3(4, 0, 0);
        instanced = instanced || p == vec3(0, 11, 0);
    }
    EXPECT_TRUE(mirrored);
    EXPECT_TRUE(instanced);
    EXPECT_EQ(obj.groups, (std::vector<std::string>{"node0_mesh0_prim0", "node1_mesh0_prim0",
                                                    "node2_mesh0_prim0_inst0",
                                                    "node2_mesh0_prim0_inst1"}));
    EXPECT_EQ(stats->bounds.min, vec3(0, 0, 0));
    EXPECT_EQ(stats->bounds.max, vec3(5, 11, 0));
}

TEST(PoseObj, UnwritablePathIsAnError) {
    const Scene s = three_placements();
    Diagnostics d;
    PoseOptions o;
    const std::string path = out_path("no_such_dir/x.obj");
    Result<ObjExportStats> stats = write_pose_obj(s, evaluate_pose(s, o, d), path, d);
    ASSERT_FALSE(stats.ok());
    EXPECT_NE(stats.error().message.find("no_such_dir/x.obj"), std::string::npos);
}

}  // namespace
}  // namespace glint
