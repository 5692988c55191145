package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertNull;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import com.fasterxml.jackson.databind.JsonNode;
import com.fasterxml.jackson.databind.ObjectMapper;
import java.util.ArrayList;
import java.util.List;
import org.junit.jupiter.api.Test;

/** Joint names, limits and mimic joints (spec/CONVENTIONS.md, section 6.5) in models and through the API. */
class JointInfoTest {
    private static final double INF = Double.POSITIVE_INFINITY;
    private static final String I4 = "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]";

    private static String row(String type, String extra) {
        return "{\"type\": \"" + type + "\", \"a\": 0.5, \"alpha\": 0.0, \"d\": 0.1, \"theta\": 0.0" + extra + "}";
    }

    private static String dh(String... rows) {
        return "{\"dh\": {\"convention\": \"standard\", \"joints\": [" + String.join(", ", rows) + "]}}";
    }

    private static Robot load(String json) {
        return ModelLoader.loadJson(json, "model.json");
    }

    private static void assertCode(String code, String json, String... mentions) {
        DiffkinException e = assertThrows(DiffkinException.class, () -> load(json));
        assertEquals(code, e.code(), e.getMessage());
        assertTrue(e.getMessage().startsWith("model.json: "), "names the source: " + e.getMessage());
        for (String m : mentions) {
            assertTrue(e.getMessage().contains(m), "mentions " + m + ": " + e.getMessage());
        }
    }

    @Test
    void jointsWithoutNamesAreNumberedAndUnlimited() {
        Robot robot = load(dh(row("revolute", ""), row("prismatic", "")));
        assertEquals(List.of("joint1", "joint2"), robot.variableNames());
        assertEquals(2, robot.chainSize());
        for (double[] limits : robot.variableLimits()) {
            assertArrayEquals(new double[] {-INF, INF}, limits);
        }
        assertNull(robot.chainJointInfo().get(1).mimic());
    }

    @Test
    void degreesApplyToRevoluteLimitsAndOffsetsOnly() {
        Robot robot = ModelLoader.loadJson(
                "{\"angle_unit\": \"deg\", "
                        + dh(
                                        row("revolute", ", \"name\": \"shoulder\", \"limits\": [-90, 180]"),
                                        row("prismatic", ", \"name\": \"slide\", \"limits\": [0.1, 0.4]"),
                                        row(
                                                "revolute",
                                                ", \"name\": \"wrist\", \"mimic\": {\"joint\": \"shoulder\", \"multiplier\": -2, \"offset\": 45}"),
                                        row("prismatic", ", \"mimic\": {\"joint\": \"slide\", \"offset\": 0.25}"))
                                .substring(1),
                "deg.json");
        assertEquals(List.of("shoulder", "slide"), robot.variableNames());
        assertArrayEquals(new double[] {-Math.PI / 2, Math.PI}, robot.variableLimits()[0], 1e-15);
        assertArrayEquals(new double[] {0.1, 0.4}, robot.variableLimits()[1]);
        assertEquals(
                new Mimic(0, -2, Math.PI / 4), robot.chainJointInfo().get(2).mimic());
        assertEquals(new Mimic(1, 1, 0.25), robot.chainJointInfo().get(3).mimic());
        assertEquals("joint4", robot.chainJointInfo().get(3).name());
    }

    @Test
    void aMimicModelHasOneColumnPerIndependentJoint() {
        Robot robot = load(dh(
                row("revolute", ", \"name\": \"a\""),
                row("revolute", ", \"name\": \"b\""),
                row(
                        "revolute",
                        ", \"name\": \"c\", \"mimic\": {\"joint\": \"a\", \"multiplier\": 2, \"offset\": 0.1}")));
        Robot free = load(dh(row("revolute", ""), row("revolute", ""), row("revolute", "")));
        assertEquals(2, robot.dof());
        assertEquals(3, robot.chainSize());
        assertEquals(List.of(0, 1), List.of(robot.variableChainIndex(0), robot.variableChainIndex(1)));
        double[] q = {0.3, -0.7};
        double[] full = {0.3, -0.7, 2 * 0.3 + 0.1};
        Fixtures.assertClose(
                free.fk(full, free.newWorkspace(), new double[16]),
                robot.fk(q, robot.newWorkspace(), new double[16]),
                4,
                1e-15,
                "T");
        double[] J_free = free.jacobian(full, Frame.SPACE, free.newWorkspace(), new double[18]);
        double[] J = robot.jacobian(q, Frame.SPACE, robot.newWorkspace(), new double[12]);
        for (int r = 0; r < 6; r++) {
            assertEquals(J_free[3 * r] + 2 * J_free[3 * r + 2], J[2 * r], 1e-15, "row " + r + ", joint a");
            assertEquals(J_free[3 * r + 1], J[2 * r + 1], 1e-15, "row " + r + ", joint b");
        }
        assertEquals(4 * 16, robot.frames(q, robot.newWorkspace(), new double[64]).length);
        assertEquals(
                "q_shape",
                assertThrows(DiffkinException.class, () -> robot.fk(full, robot.newWorkspace(), new double[16]))
                        .code());
    }

    @Test
    void poeJointsGiveOneEntryPerScrew() {
        String poe = "{\"poe\": {\"form\": \"space\", \"screws\": [[0,0,1,0,0,0], [0,0,0,0,0,1]], \"M\": " + I4
                + ", \"joints\": [%s]}}";
        Robot robot = load(
                String.format(poe, "{\"name\": \"turn\", \"limits\": [-1, 1]}, {\"mimic\": {\"joint\": \"turn\"}}"));
        assertEquals(List.of("turn"), robot.variableNames());
        assertEquals(
                new JointInfo("joint2", -INF, INF, new Mimic(0, 1, 0)),
                robot.chainJointInfo().get(1));
        assertCode("wrong_shape", String.format(poe, "{}"), "poe.joints", "2", "got 1");
        assertCode("unknown_field", String.format(poe, "{}, {\"type\": \"revolute\"}"), "poe.joints[1]", "\"type\"");
        assertCode("wrong_type", String.format(poe, "{}, 3"), "poe.joints[1]", "object");
        assertCode("wrong_type", String.format(poe, "").replace("[]", "{}"), "poe.joints", "array");
    }

    @Test
    void duplicateName() {
        assertCode(
                "duplicate_name",
                dh(row("revolute", ", \"name\": \"a\""), row("revolute", ", \"name\": \"a\"")),
                "dh.joints",
                "joint 1 (\"a\")",
                "joint 0");
        assertCode(
                "duplicate_name",
                dh(row("revolute", ", \"name\": \"joint2\""), row("revolute", "")),
                "joint 1 (\"joint2\")");
    }

    @Test
    void badLimits() {
        assertCode(
                "bad_limits", dh(row("revolute", ", \"limits\": [1, -1]")), "joint 0 (\"joint1\")", "lower <= upper");
        assertCode("wrong_shape", dh(row("revolute", ", \"limits\": [1, 2, 3]")), "dh.joints[0].limits", "2");
        assertCode("wrong_type", dh(row("revolute", ", \"limits\": [\"-1\", 1]")), "dh.joints[0].limits[0]");
        assertCode("non_finite", dh(row("revolute", ", \"limits\": [-1e999, 1]")), "dh.joints[0].limits[0]");
        load(dh(row("revolute", ", \"limits\": [0.5, 0.5]")));
    }

    @Test
    void badMimic() {
        String a = row("revolute", ", \"name\": \"a\"");
        assertCode(
                "bad_mimic",
                dh(a, row("revolute", ", \"mimic\": {\"joint\": \"z\"}")),
                "dh.joints[1].mimic.joint",
                "\"z\"");
        assertCode(
                "bad_mimic",
                dh(a, row("revolute", ", \"name\": \"b\", \"mimic\": {\"joint\": \"b\"}")),
                "joint 1 (\"b\")");
        assertCode(
                "bad_mimic",
                dh(
                        a,
                        row("revolute", ", \"name\": \"b\", \"mimic\": {\"joint\": \"a\"}"),
                        row("revolute", ", \"mimic\": {\"joint\": \"b\"}")),
                "joint 2",
                "itself a follower");
        assertCode(
                "missing_field",
                dh(a, row("revolute", ", \"mimic\": {\"multiplier\": 2}")),
                "dh.joints[1].mimic",
                "\"joint\"");
        assertCode(
                "unknown_field", dh(a, row("revolute", ", \"mimic\": {\"joint\": \"a\", \"scale\": 2}")), "\"scale\"");
        assertCode("wrong_type", dh(a, row("revolute", ", \"mimic\": \"a\"")), "dh.joints[1].mimic");
        assertCode("wrong_type", dh(row("revolute", ", \"name\": 7")), "dh.joints[0].name", "string");
    }

    @Test
    void withJointInfoChecksEveryEntry() {
        Robot robot = Robot.fromDh(
                List.of(DHJoint.revolute(1, 0, 0, 0), DHJoint.revolute(1, 0, 0, 0)), DHConvention.STANDARD, null, null);
        JointInfo free = JointInfo.unlimited(null);
        assertApiCode("wrong_shape", () -> robot.withJointInfo(List.of(free)), "expected 2 entries, got 1");
        assertApiCode("wrong_type", () -> robot.withJointInfo(nullEntry(free)), "joint 1");
        assertApiCode(
                "bad_limits",
                () -> robot.withJointInfo(List.of(free, new JointInfo(null, Double.NaN, 1, null))),
                "joint 1 (\"joint2\")");
        assertApiCode(
                "bad_mimic",
                () -> robot.withJointInfo(List.of(free, new JointInfo(null, -INF, INF, new Mimic(5, 1, 0)))),
                "index 5");
        assertApiCode(
                "non_finite",
                () -> robot.withJointInfo(List.of(free, new JointInfo(null, -INF, INF, new Mimic(0, Double.NaN, 0)))),
                "multiplier");
        Robot named = robot.withJointInfo(List.of(new JointInfo("x", -1, 1, null), JointInfo.unlimited("")));
        assertEquals(List.of("x", "joint2"), named.variableNames());
        assertTrue(named.chainJointInfo().get(0).limited());
        assertThrows(
                UnsupportedOperationException.class,
                () -> named.chainJointInfo().clear());
        named.variableLimits()[0][0] = 7;
        assertEquals(-1, named.variableLimits()[0][0], "limits() returns copies");
    }

    /** The model of spec/vectors/joints.json whose name is {@code name}. */
    private static Robot vectorModel(String name) throws Exception {
        JsonNode root = new ObjectMapper()
                .readTree(Fixtures.repo().resolve("spec/vectors/joints.json").toFile());
        for (JsonNode group : root.get("groups")) {
            if (group.get("model").path("name").asText().equals(name)) {
                return ModelLoader.loadJson(
                        group.get("model").toString(),
                        "joints.json",
                        Fixtures.repo().resolve("spec/vectors"));
            }
        }
        throw new AssertionError("spec/vectors/joints.json has no model " + name);
    }

    @Test
    void chainJointsAndJointVariablesAreTwoIndexSpaces() throws Exception {
        Robot robot = vectorModel("DH modified with a follower before a prismatic joint");
        assertEquals(4, robot.chainSize());
        assertEquals(3, robot.dof());
        assertTrue(robot.hasFollowers());
        assertEquals(
                List.of(JointType.REVOLUTE, JointType.REVOLUTE, JointType.PRISMATIC, JointType.REVOLUTE),
                List.of(
                        robot.chainJointType(0),
                        robot.chainJointType(1),
                        robot.chainJointType(2),
                        robot.chainJointType(3)));
        assertEquals(
                List.of(JointType.REVOLUTE, JointType.PRISMATIC, JointType.REVOLUTE),
                List.of(robot.variableType(0), robot.variableType(1), robot.variableType(2)));
        assertEquals(JointType.PRISMATIC, robot.variableType(1), "q[1] is the slide");
        assertEquals(JointType.REVOLUTE, robot.chainJointType(1), "chain joint 1 is the coupled joint");
        assertEquals(List.of("turn", "slide", "wrist"), robot.variableNames());
        assertEquals(
                List.of(0, 2, 3),
                List.of(robot.variableChainIndex(0), robot.variableChainIndex(1), robot.variableChainIndex(2)));
        assertEquals(-170 * Math.PI / 180, robot.variableLower(0), 1e-15, "degrees, as radians");
        assertEquals(170 * Math.PI / 180, robot.variableUpper(0), 1e-15);
        assertEquals(List.of(0.0, 0.8), List.of(robot.variableLower(1), robot.variableUpper(1)), "metres");
        assertEquals(List.of(-INF, INF), List.of(robot.variableLower(2), robot.variableUpper(2)));
        assertEquals(0.0, robot.variablePitch(1));
        assertEquals(0.0, robot.chainJointPitch(1));
        assertEquals(
                new Mimic(0, 0.5, 10 * Math.PI / 180),
                robot.chainJointInfo().get(1).mimic());
        assertEquals(List.of(), robot.offChain());
        assertApiCode("out_of_range", () -> robot.variableType(3), "joint variable");
        assertApiCode("out_of_range", () -> robot.variableName(-1), "joint variable");
        assertApiCode("out_of_range", () -> robot.variableChainIndex(3), "joint variable");
        assertApiCode("out_of_range", () -> robot.chainJointType(4), "chain joint");
        assertApiCode("out_of_range", () -> robot.chainJointPitch(-1), "chain joint");
        Robot free = load(dh(row("revolute", ""), row("prismatic", "")));
        assertFalse(free.hasFollowers());
        assertEquals(List.of(0, 1), List.of(free.variableChainIndex(0), free.variableChainIndex(1)));
    }

    @Test
    void offChainLeadersInModels() {
        String chain = row("revolute", ", \"name\": \"a\"") + ", "
                + row(
                        "prismatic",
                        ", \"name\": \"b\", \"mimic\": {\"joint\": \"finger\", \"multiplier\": -2, \"offset\": 0.01}")
                + ", " + row("revolute", ", \"name\": \"c\", \"mimic\": {\"joint\": \"thumb\", \"offset\": 90}");
        String model = "{\"angle_unit\": \"deg\", \"dh\": {\"convention\": \"standard\", \"joints\": [" + chain
                + "], \"off_chain\": [{\"name\": \"thumb\", \"type\": \"revolute\", \"limits\": [-90, 45]}, "
                + "{\"name\": \"finger\", \"type\": \"prismatic\", \"limits\": [0, 0.04]}]}}";
        Robot robot = load(model);
        assertEquals(List.of("a", "finger", "thumb"), robot.variableNames());
        assertEquals(
                List.of(0, -1, -1),
                List.of(robot.variableChainIndex(0), robot.variableChainIndex(1), robot.variableChainIndex(2)));
        assertEquals(
                List.of(JointType.REVOLUTE, JointType.PRISMATIC, JointType.REVOLUTE),
                List.of(robot.variableType(0), robot.variableType(1), robot.variableType(2)));
        assertEquals(
                List.of(
                        new OffChainJoint("thumb", JointType.REVOLUTE, -Math.PI / 2, Math.PI / 4),
                        new OffChainJoint("finger", JointType.PRISMATIC, 0, 0.04)),
                robot.offChain());
        assertEquals(Mimic.offChain(1, -2, 0.01), robot.chainJointInfo().get(1).mimic());
        assertEquals(
                Mimic.offChain(0, 1, Math.PI / 2), robot.chainJointInfo().get(2).mimic());
        assertArrayEquals(new double[] {0, 0.04}, robot.variableLimits()[1]);
        Robot free = load(dh(row("revolute", ""), row("prismatic", ""), row("revolute", "")));
        double[] q = {0.3, 0.02, -0.4};
        double[] full = {0.3, -2 * 0.02 + 0.01, -0.4 + Math.PI / 2};
        Fixtures.assertClose(
                free.fk(full, free.newWorkspace(), new double[16]),
                robot.fk(q, robot.newWorkspace(), new double[16]),
                4,
                1e-15,
                "T");
        double[] J_free = free.jacobian(full, Frame.BODY, free.newWorkspace(), new double[18]);
        double[] J = robot.jacobian(q, Frame.BODY, robot.newWorkspace(), new double[18]);
        for (int r = 0; r < 6; r++) {
            assertEquals(J_free[3 * r], J[3 * r], 1e-15, "row " + r + ", a");
            assertEquals(-2 * J_free[3 * r + 1], J[3 * r + 1], 1e-15, "row " + r + ", finger: -2 b's column");
            assertEquals(J_free[3 * r + 2], J[3 * r + 2], 1e-15, "row " + r + ", thumb: c's column");
        }
        String two = "{\"dh\": {\"convention\": \"standard\", \"joints\": [" + row("revolute", ", \"name\": \"a\"")
                + ", " + row("revolute", ", \"mimic\": {\"joint\": \"f\"}") + "], \"off_chain\": [%s]}}";
        assertCode(
                "duplicate_name",
                String.format(two, "{\"name\": \"a\", \"type\": \"revolute\"}"),
                "dh.off_chain",
                "off-chain leader 0 (\"a\")",
                "joint 0");
        assertCode(
                "duplicate_name",
                String.format(two, "{\"name\": \"joint2\", \"type\": \"revolute\"}"),
                "off-chain leader 0 (\"joint2\")",
                "joint 1");
        assertCode(
                "bad_mimic",
                String.format(
                        two,
                        "{\"name\": \"f\", \"type\": \"revolute\"}, " + "{\"name\": \"g\", \"type\": \"prismatic\"}"),
                "dh.off_chain",
                "off-chain leader 1 (\"g\")",
                "leads no");
        assertCode(
                "bad_mimic",
                String.format(two, "{\"name\": \"g\", \"type\": \"revolute\"}"),
                "dh.joints[1].mimic.joint",
                "\"f\"");
        assertCode(
                "bad_limits",
                String.format(two, "{\"name\": \"f\", \"type\": \"revolute\", \"limits\": [1, 0]}"),
                "dh.off_chain",
                "off-chain leader 0 (\"f\")",
                "lower <= upper");
        assertCode(
                "unknown_joint_type",
                String.format(two, "{\"name\": \"f\", \"type\": \"screw\"}"),
                "dh.off_chain[0].type",
                "\"screw\"");
        assertCode("missing_field", String.format(two, "{\"name\": \"f\"}"), "dh.off_chain[0]", "\"type\"");
        assertCode("wrong_type", String.format(two, "{\"name\": 3, \"type\": \"revolute\"}"), "dh.off_chain[0].name");
        assertCode(
                "wrong_shape",
                String.format(two, "{\"name\": \"f\", \"type\": \"revolute\", \"limits\": [1]}"),
                "dh.off_chain[0].limits");
        String poe = "{\"poe\": {\"form\": \"space\", \"screws\": [[0,0,1,0,0,0]], \"M\": " + I4
                + ", \"off_chain\": [{\"name\": \"f\", \"type\": \"revolute\"}]}}";
        assertCode("bad_mimic", poe, "poe.off_chain", "off-chain leader 0 (\"f\")", "leads no");
    }

    @Test
    void offChainLeadersThroughTheApi() {
        Robot robot = Robot.fromDh(
                List.of(DHJoint.revolute(1, 0, 0, 0), DHJoint.prismatic(0, 0, 0, 0), DHJoint.revolute(1, 0, 0, 0)),
                DHConvention.STANDARD,
                null,
                null);
        JointInfo free = JointInfo.unlimited(null);
        JointInfo follower = new JointInfo(null, -INF, INF, Mimic.offChain(0, 1, 0));
        OffChainJoint finger = new OffChainJoint("finger", JointType.PRISMATIC, 0, 0.04);
        Robot gripper = robot.withJointInfo(List.of(free, follower, free), List.of(finger));
        assertEquals(List.of("joint1", "finger", "joint3"), gripper.variableNames());
        assertEquals(List.of(finger), gripper.toPoe(PoeForm.BODY).offChain(), "toPoe keeps them");
        assertEquals(
                List.of(finger), gripper.withName("g").withBaseTool(null, null).offChain());
        assertEquals(
                List.of(), gripper.withJointInfo(List.of(free, free, free)).offChain(), "withJointInfo replaces them");
        assertApiCode(
                "bad_mimic",
                () -> robot.withJointInfo(List.of(free, follower, free), List.of()),
                "off-chain leader index 0");
        assertApiCode(
                "bad_mimic",
                () -> robot.withJointInfo(List.of(free, free, free), List.of(finger)),
                "off-chain leader 0 (\"finger\"): leads no chain joint");
        assertApiCode(
                "duplicate_name",
                () -> robot.withJointInfo(
                        List.of(free, follower, free), List.of(new OffChainJoint("joint3", JointType.PRISMATIC, 0, 1))),
                "off-chain leader 0 (\"joint3\")");
        assertApiCode(
                "duplicate_name",
                () -> robot.withJointInfo(
                        List.of(free, follower, new JointInfo(null, -INF, INF, Mimic.offChain(1, 1, 0))),
                        List.of(finger, finger)),
                "off-chain leader 1");
        assertApiCode(
                "unknown_joint_type",
                () -> robot.withJointInfo(
                        List.of(free, follower, free), List.of(OffChainJoint.unlimited("s", JointType.SCREW))),
                "off-chain leader 0 (\"s\")");
        assertApiCode(
                "unknown_joint_type",
                () -> robot.withJointInfo(List.of(free, follower, free), List.of(OffChainJoint.unlimited("s", null))),
                "got null");
        assertApiCode(
                "bad_limits",
                () -> robot.withJointInfo(
                        List.of(free, follower, free),
                        List.of(new OffChainJoint("f", JointType.REVOLUTE, Double.NaN, 0))),
                "off-chain leader 0 (\"f\")");
        assertApiCode(
                "wrong_type",
                () -> robot.withJointInfo(
                        List.of(free, follower, free), List.of(OffChainJoint.unlimited("", JointType.REVOLUTE))),
                "off-chain leader 0: expected a name");
        assertApiCode("wrong_shape", () -> robot.withJointInfo(List.of(free, follower, free), null), "off-chain");
        assertApiCode(
                "non_finite",
                () -> robot.withJointInfo(
                        List.of(free, new JointInfo(null, -INF, INF, Mimic.offChain(0, INF, 0)), free),
                        List.of(finger)),
                "multiplier");
    }

    private static List<JointInfo> nullEntry(JointInfo first) {
        List<JointInfo> info = new ArrayList<>();
        info.add(first);
        info.add(null);
        return info;
    }

    private static void assertApiCode(String code, org.junit.jupiter.api.function.Executable call, String mention) {
        DiffkinException e = assertThrows(DiffkinException.class, call);
        assertEquals(code, e.code(), e.getMessage());
        assertTrue(e.getMessage().contains(mention), "mentions " + mention + ": " + e.getMessage());
    }
}
