package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertNull;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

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
        assertEquals(List.of("joint1", "joint2"), robot.jointNames());
        assertEquals(2, robot.chainSize());
        for (double[] limits : robot.limits()) {
            assertArrayEquals(new double[] {-INF, INF}, limits);
        }
        assertNull(robot.jointInfo().get(1).mimic());
    }

    @Test
    void degreesApplyToRevoluteLimitsAndOffsetsOnly() {
        Robot robot = ModelLoader.loadJson("{\"angle_unit\": \"deg\", " + dh(
                row("revolute", ", \"name\": \"shoulder\", \"limits\": [-90, 180]"),
                row("prismatic", ", \"name\": \"slide\", \"limits\": [0.1, 0.4]"),
                row("revolute", ", \"name\": \"wrist\", \"mimic\": {\"joint\": \"shoulder\", \"multiplier\": -2, \"offset\": 45}"),
                row("prismatic", ", \"mimic\": {\"joint\": \"slide\", \"offset\": 0.25}")).substring(1), "deg.json");
        assertEquals(List.of("shoulder", "slide"), robot.jointNames());
        assertArrayEquals(new double[] {-Math.PI / 2, Math.PI}, robot.limits()[0], 1e-15);
        assertArrayEquals(new double[] {0.1, 0.4}, robot.limits()[1]);
        assertEquals(new Mimic(0, -2, Math.PI / 4), robot.jointInfo().get(2).mimic());
        assertEquals(new Mimic(1, 1, 0.25), robot.jointInfo().get(3).mimic());
        assertEquals("joint4", robot.jointInfo().get(3).name());
    }

    @Test
    void aMimicModelHasOneColumnPerIndependentJoint() {
        Robot robot = load(dh(row("revolute", ", \"name\": \"a\""), row("revolute", ", \"name\": \"b\""),
                row("revolute", ", \"name\": \"c\", \"mimic\": {\"joint\": \"a\", \"multiplier\": 2, \"offset\": 0.1}")));
        Robot free = load(dh(row("revolute", ""), row("revolute", ""), row("revolute", "")));
        assertEquals(2, robot.dof());
        assertEquals(3, robot.chainSize());
        assertEquals(List.of(0, 1), List.of(robot.chainIndex(0), robot.chainIndex(1)));
        double[] q = {0.3, -0.7};
        double[] full = {0.3, -0.7, 2 * 0.3 + 0.1};
        Fixtures.assertClose(free.fk(full, free.newWorkspace(), new double[16]),
                robot.fk(q, robot.newWorkspace(), new double[16]), 4, 1e-15, "T");
        double[] J_free = free.jacobian(full, Frame.SPACE, free.newWorkspace(), new double[18]);
        double[] J = robot.jacobian(q, Frame.SPACE, robot.newWorkspace(), new double[12]);
        for (int r = 0; r < 6; r++) {
            assertEquals(J_free[3 * r] + 2 * J_free[3 * r + 2], J[2 * r], 1e-15, "row " + r + ", joint a");
            assertEquals(J_free[3 * r + 1], J[2 * r + 1], 1e-15, "row " + r + ", joint b");
        }
        assertEquals(4 * 16, robot.frames(q, robot.newWorkspace(), new double[64]).length);
        assertEquals("q_shape", assertThrows(DiffkinException.class,
                () -> robot.fk(full, robot.newWorkspace(), new double[16])).code());
    }

    @Test
    void poeJointsGiveOneEntryPerScrew() {
        String poe = "{\"poe\": {\"form\": \"space\", \"screws\": [[0,0,1,0,0,0], [0,0,0,0,0,1]], \"M\": " + I4
                + ", \"joints\": [%s]}}";
        Robot robot = load(String.format(poe, "{\"name\": \"turn\", \"limits\": [-1, 1]}, {\"mimic\": {\"joint\": \"turn\"}}"));
        assertEquals(List.of("turn"), robot.jointNames());
        assertEquals(new JointInfo("joint2", -INF, INF, new Mimic(0, 1, 0)), robot.jointInfo().get(1));
        assertCode("wrong_shape", String.format(poe, "{}"), "poe.joints", "2", "got 1");
        assertCode("unknown_field", String.format(poe, "{}, {\"type\": \"revolute\"}"), "poe.joints[1]", "\"type\"");
        assertCode("wrong_type", String.format(poe, "{}, 3"), "poe.joints[1]", "object");
        assertCode("wrong_type", String.format(poe, "").replace("[]", "{}"), "poe.joints", "array");
    }

    @Test
    void duplicateName() {
        assertCode("duplicate_name", dh(row("revolute", ", \"name\": \"a\""), row("revolute", ", \"name\": \"a\"")),
                "dh.joints", "joint 1 (\"a\")", "joint 0");
        assertCode("duplicate_name", dh(row("revolute", ", \"name\": \"joint2\""), row("revolute", "")),
                "joint 1 (\"joint2\")");
    }

    @Test
    void badLimits() {
        assertCode("bad_limits", dh(row("revolute", ", \"limits\": [1, -1]")), "joint 0 (\"joint1\")", "lower <= upper");
        assertCode("wrong_shape", dh(row("revolute", ", \"limits\": [1, 2, 3]")), "dh.joints[0].limits", "2");
        assertCode("wrong_type", dh(row("revolute", ", \"limits\": [\"-1\", 1]")), "dh.joints[0].limits[0]");
        assertCode("non_finite", dh(row("revolute", ", \"limits\": [-1e999, 1]")), "dh.joints[0].limits[0]");
        load(dh(row("revolute", ", \"limits\": [0.5, 0.5]")));
    }

    @Test
    void badMimic() {
        String a = row("revolute", ", \"name\": \"a\"");
        assertCode("bad_mimic", dh(a, row("revolute", ", \"mimic\": {\"joint\": \"z\"}")), "dh.joints[1].mimic.joint", "\"z\"");
        assertCode("bad_mimic", dh(a, row("revolute", ", \"name\": \"b\", \"mimic\": {\"joint\": \"b\"}")), "joint 1 (\"b\")");
        assertCode("bad_mimic", dh(a, row("revolute", ", \"name\": \"b\", \"mimic\": {\"joint\": \"a\"}"),
                row("revolute", ", \"mimic\": {\"joint\": \"b\"}")), "joint 2", "itself a follower");
        assertCode("missing_field", dh(a, row("revolute", ", \"mimic\": {\"multiplier\": 2}")), "dh.joints[1].mimic", "\"joint\"");
        assertCode("unknown_field", dh(a, row("revolute", ", \"mimic\": {\"joint\": \"a\", \"scale\": 2}")), "\"scale\"");
        assertCode("wrong_type", dh(a, row("revolute", ", \"mimic\": \"a\"")), "dh.joints[1].mimic");
        assertCode("wrong_type", dh(row("revolute", ", \"name\": 7")), "dh.joints[0].name", "string");
    }

    @Test
    void withJointInfoChecksEveryEntry() {
        Robot robot = Robot.fromDh(List.of(DHJoint.revolute(1, 0, 0, 0), DHJoint.revolute(1, 0, 0, 0)),
                DHConvention.STANDARD, null, null);
        JointInfo free = JointInfo.unlimited(null);
        assertApiCode("wrong_shape", () -> robot.withJointInfo(List.of(free)), "expected 2 entries, got 1");
        assertApiCode("wrong_type", () -> robot.withJointInfo(nullEntry(free)), "joint 1");
        assertApiCode("bad_limits", () -> robot.withJointInfo(List.of(free,
                new JointInfo(null, Double.NaN, 1, null))), "joint 1 (\"joint2\")");
        assertApiCode("bad_mimic", () -> robot.withJointInfo(List.of(free,
                new JointInfo(null, -INF, INF, new Mimic(5, 1, 0)))), "index 5");
        assertApiCode("non_finite", () -> robot.withJointInfo(List.of(free,
                new JointInfo(null, -INF, INF, new Mimic(0, Double.NaN, 0)))), "multiplier");
        Robot named = robot.withJointInfo(List.of(new JointInfo("x", -1, 1, null), JointInfo.unlimited("")));
        assertEquals(List.of("x", "joint2"), named.jointNames());
        assertTrue(named.jointInfo().get(0).limited());
        assertThrows(UnsupportedOperationException.class, () -> named.jointInfo().clear());
        named.limits()[0][0] = 7;
        assertEquals(-1, named.limits()[0][0], "limits() returns copies");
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
