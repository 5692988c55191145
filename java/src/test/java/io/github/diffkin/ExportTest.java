package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import com.fasterxml.jackson.databind.JsonNode;
import com.fasterxml.jackson.databind.ObjectMapper;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.List;
import java.util.stream.Stream;
import org.junit.jupiter.api.DynamicTest;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.TestFactory;

/**
 * Export (spec/CONVENTIONS.md, section 8): {@link ModelLoader#toJson} and
 * {@link ModelLoader#toUrdf} read back as the same robot, for the built-in models, the URDF
 * copies, and robots with limits, mimics, screws, bases and tools.
 */
class ExportTest {
    private static final Path URDFS = Fixtures.repo().resolve("spec/vectors/urdf");
    private static final double TOL = 1e-9;

    /**
     * Both exports read back with the same kinematics and joint information, but for a
     * prismatic joint without limits, which a URDF holds as limited to ±1e9 m
     * (spec/CONVENTIONS.md, section 8).
     */
    static void assertRoundTrips(Robot robot) {
        double[] q = new double[robot.dof()];
        for (int i = 0; i < q.length; i++) {
            q[i] = 0.4 - 0.3 * i;
        }
        Robot json = ModelLoader.loadJson(ModelLoader.toJson(robot), "export.json");
        KinematicsProperties.assertSameKinematics(robot, json, q, TOL);
        assertEquals(robot.jointInfo(), json.jointInfo(), "toJson joint information");
        assertEquals(robot.name(), json.name(), "toJson name");
        Fixtures.assertClose(robot.base(), json.base(), 4, 1e-15, "toJson base");
        Fixtures.assertClose(robot.tool(), json.tool(), 4, 1e-15, "toJson tool");
        Robot urdf = ModelLoader.loadUrdf(ModelLoader.toUrdf(robot), "base_link", "tool0", "export.urdf");
        KinematicsProperties.assertSameKinematics(robot, urdf, q, TOL);
        List<JointInfo> expected = new ArrayList<>();
        for (int i = 0; i < robot.chainSize(); i++) {
            JointInfo j = robot.jointInfo().get(i);
            boolean slide = robot.jointType(i) == JointType.PRISMATIC;
            expected.add(!slide ? j : new JointInfo(j.name(), Double.isFinite(j.lower()) ? j.lower() : -1e9,
                    Double.isFinite(j.upper()) ? j.upper() : 1e9, j.mimic()));
        }
        assertEquals(expected, urdf.jointInfo(), "toUrdf joint information");
        assertEquals(robot.name().isEmpty() ? "robot" : robot.name(), urdf.name(), "toUrdf name");
    }

    @Test
    void anyNameRoundTrips() {
        String[] names = {"q\"uote", "<tag>", "a&b", "it's", "&amp;", "tab\there", "two\nlines", "cr\rlf", "\u00e9\u4e2d\ud83d\ude00",
            "\"/><joint name=\"x"};
        List<JointInfo> info = new ArrayList<>();
        List<DHJoint> rows = new ArrayList<>();
        for (int i = 0; i < names.length; i++) {
            info.add(i == 1 ? new JointInfo(names[i], -1, 1, new Mimic(0, 0.5, 0)) : JointInfo.unlimited(names[i]));
            rows.add(DHJoint.revolute(0.1 * (i + 1), 0.2, 0.05, 0.1));
        }
        Robot robot = Robot.fromDh(rows, DHConvention.STANDARD, null, null).withJointInfo(info)
                .withName("a \"robot\" & <'arm'>\n");
        assertRoundTrips(robot);
        String urdf = ModelLoader.toUrdf(robot);
        assertTrue(urdf.contains("<joint name=\"it&apos;s\""), urdf);
        assertTrue(urdf.contains("<robot name=\"a &quot;robot&quot; &amp; &lt;&apos;arm&apos;&gt;&#10;\">"), urdf);
        assertTrue(urdf.contains("<mimic joint=\"q&quot;uote\""), urdf);
    }

    @Test
    void limitsAsUrdfdomAndPinocchioRequire() {
        Robot robot = Robot.fromDh(List.of(DHJoint.revolute(0.3, 0.2, 0.1, 0), DHJoint.revolute(0.2, 0, 0, 0),
                DHJoint.prismatic(0.1, 0.3, 0.2, 0), DHJoint.prismatic(0, 0, 0.1, 0), DHJoint.prismatic(0, 0.4, 0, 0)),
                DHConvention.STANDARD, null, null)
                .withJointInfo(List.of(new JointInfo("r", -1.5, 2.5, null), JointInfo.unlimited("c"),
                        new JointInfo("p", -0.25, 0.5, null), JointInfo.unlimited("free"),
                        new JointInfo("half", 0, Double.POSITIVE_INFINITY, null)));
        String urdf = ModelLoader.toUrdf(robot);
        assertTrue(urdf.contains("<joint name=\"r\" type=\"revolute\">"), urdf);
        assertTrue(urdf.contains("<limit lower=\"-1.5\" upper=\"2.5\" effort=\"1e9\" velocity=\"1e9\"/>"), urdf);
        assertTrue(urdf.contains("<joint name=\"c\" type=\"continuous\">"), urdf);
        assertTrue(urdf.contains("<limit lower=\"-0.25\" upper=\"0.5\" effort=\"1e9\" velocity=\"1e9\"/>"), urdf);
        assertTrue(urdf.contains("<limit lower=\"-1e9\" upper=\"1e9\" effort=\"1e9\" velocity=\"1e9\"/>"), urdf);
        assertTrue(urdf.contains("<limit lower=\"0\" upper=\"1e9\" effort=\"1e9\" velocity=\"1e9\"/>"), urdf);
        assertEquals(4, urdf.split("<limit ", -1).length - 1, "one <limit> per revolute or prismatic joint: " + urdf);
        assertFalse(urdf.contains("\"0\" velocity") || urdf.contains("effort=\"0\""), urdf);
        Robot back = ModelLoader.loadUrdf(urdf, "base_link", "tool0", "export.urdf");
        KinematicsProperties.assertSameKinematics(robot, back, new double[] {0.4, -0.3, 0.2, 0.1, -0.2}, TOL);
        assertEquals(new JointInfo("half", 0, 1e9, null), back.jointInfo().get(4));
        assertEquals(new JointInfo("free", -1e9, 1e9, null), back.jointInfo().get(3));
        assertEquals(JointInfo.unlimited("c"), back.jointInfo().get(1));
    }

    @TestFactory
    Stream<DynamicTest> builtInModels() {
        return ModelLoader.models().stream().map(name -> DynamicTest.dynamicTest(name,
                () -> assertRoundTrips(ModelLoader.load(name))));
    }

    @Test
    void urdfCopies() {
        assertRoundTrips(ModelLoader.load(URDFS.resolve("ur5.urdf"), "base_link", "tool0"));
        assertRoundTrips(ModelLoader.load(URDFS.resolve("panda.urdf"), null, "panda_leftfinger"));
    }

    @Test
    void limitsMimicsBaseAndTool() {
        double[] base = SE3.exp(new double[] {0.3, -0.2, 1.1, 0.5, 0.1, -0.4}, new double[16]);
        double[] tool = SE3.exp(new double[] {0, 0.4, 0, 0, 0, 0.12}, new double[16]);
        Robot robot = Robot.fromDh(List.of(DHJoint.revolute(0.3, Math.PI / 2, 0.2, 0.1), DHJoint.prismatic(0, 0, 0.1, 0.4),
                DHJoint.revolute(0.2, -Math.PI / 2, 0, 0), DHJoint.revolute(0.1, 0, 0, 0)), DHConvention.MODIFIED, base, tool)
                .withJointInfo(List.of(new JointInfo("shoulder", -1.5, 2.5, null), new JointInfo("slide", 0, 0.3, null),
                        JointInfo.unlimited("elbow"), new JointInfo("follower", -1, 1, new Mimic(2, -0.75, 0.3))))
                .withName("arm & \"hand\" <1>");
        assertRoundTrips(robot);
        String urdf = ModelLoader.toUrdf(robot);
        assertTrue(urdf.contains("<mimic joint=\"elbow\" multiplier=\"-0.75\" offset=\"0.3\"/>"), urdf);
        assertTrue(urdf.contains("<joint name=\"elbow\" type=\"continuous\">"), urdf);
    }

    @Test
    void theModelIsInPoeSpaceForm() throws Exception {
        Robot puma = ModelLoader.load("puma560");
        JsonNode model = new ObjectMapper().readTree(ModelLoader.toJson(puma));
        assertEquals("PUMA 560", model.get("name").textValue());
        assertEquals("space", model.get("poe").get("form").textValue());
        assertEquals(6, model.get("poe").get("screws").size());
        assertEquals("joint6", model.get("poe").get("joints").get(5).get("name").textValue());
        assertFalse(model.get("poe").get("joints").get(0).has("limits"), "unlimited joints have no limits");
        assertTrue(model.has("base") && model.has("tool") && !model.has("dh"));
    }

    @Test
    void screwJointsHaveNoUrdf() {
        Robot helical = Robot.fromPoe(new double[][] {{0, 0, 1, 0, 0, 0.05}, {1, 0, 0, 0, 0, 0}},
                SE3.identity(new double[16]), PoeForm.SPACE, null, null);
        KinematicsProperties.assertSameKinematics(helical,
                ModelLoader.loadJson(ModelLoader.toJson(helical), "export.json"), new double[] {0.3, 0.2}, TOL);
        DiffkinException e = assertThrows(DiffkinException.class, () -> ModelLoader.toUrdf(helical));
        assertEquals("unsupported_joint", e.code());
        assertTrue(e.getMessage().contains("joint \"joint1\"") && e.getMessage().contains("0.05"), e.getMessage());
    }

    @Test
    void aModelFileHoldsTwoLimitsOrNone() {
        Robot robot = ModelLoader.load("planar2r").withJointInfo(List.of(
                new JointInfo("a", -1, Double.POSITIVE_INFINITY, null), JointInfo.unlimited("b")));
        DiffkinException e = assertThrows(DiffkinException.class, () -> ModelLoader.toJson(robot));
        assertEquals("bad_limits", e.code());
        assertTrue(e.getMessage().contains("joint \"a\""), e.getMessage());
    }
}
