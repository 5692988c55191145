package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import com.fasterxml.jackson.databind.JsonNode;
import com.fasterxml.jackson.databind.ObjectMapper;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.HashMap;
import java.util.HashSet;
import java.util.List;
import java.util.Map;
import java.util.Set;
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
     * Both exports read back with the same kinematics, joint variables and joint information,
     * but for a prismatic joint without limits, which a URDF holds as limited to ±1e9 m
     * (spec/CONVENTIONS.md, section 8). The model keeps the off-chain leaders as they were
     * given; the URDF reads them back in the order of their first followers, so its joint
     * information is compared by the leaders' names.
     */
    static void assertRoundTrips(Robot robot) {
        double[] q = new double[robot.dof()];
        for (int i = 0; i < q.length; i++) {
            q[i] = 0.4 - 0.3 * i;
        }
        Robot json = ModelLoader.loadJson(ModelLoader.toJson(robot), "export.json");
        KinematicsProperties.assertSameKinematics(robot, json, q, TOL);
        assertEquals(robot.chainJointInfo(), json.chainJointInfo(), "toJson joint information");
        assertEquals(robot.offChain(), json.offChain(), "toJson off-chain leaders");
        assertEquals(robot.name(), json.name(), "toJson name");
        Fixtures.assertClose(robot.base(), json.base(), 4, 1e-15, "toJson base");
        Fixtures.assertClose(robot.tool(), json.tool(), 4, 1e-15, "toJson tool");
        Robot urdf = ModelLoader.loadUrdf(ModelLoader.toUrdf(robot), "base_link", "tool0", "export.urdf");
        KinematicsProperties.assertSameKinematics(robot, urdf, q, TOL);
        Set<String> held = heldLimited(robot);
        List<String> expected = new ArrayList<>(), actual = new ArrayList<>();
        for (int i = 0; i < robot.chainSize(); i++) {
            expected.add(describe(robot, robot.chainJointInfo().get(i), held));
            actual.add(describe(urdf, urdf.chainJointInfo().get(i), Set.of()));
        }
        assertEquals(expected, actual, "toUrdf joint information");
        for (int k = 0; k < robot.dof(); k++) {
            assertEquals(robot.variableName(k), urdf.variableName(k), "toUrdf variable " + k);
            assertEquals(robot.variableType(k), urdf.variableType(k), "toUrdf variable " + k + " type");
            assertEquals(
                    robot.variableChainIndex(k), urdf.variableChainIndex(k), "toUrdf variable " + k + " chain index");
            boolean slide = held.contains(robot.variableName(k));
            assertEquals(
                    List.of(
                            slide ? urdfLimit(robot.variableLower(k)) : robot.variableLower(k),
                            slide ? urdfLimit(robot.variableUpper(k)) : robot.variableUpper(k)),
                    List.of(urdf.variableLower(k), urdf.variableUpper(k)),
                    "toUrdf variable " + k + " limits");
        }
        assertEquals(robot.name().isEmpty() ? "robot" : robot.name(), urdf.name(), "toUrdf name");
    }

    /**
     * The joints whose missing limits an exported URDF holds as ±1e9 (spec/CONVENTIONS.md,
     * section 8): every prismatic joint, and the revolute joints without limits that a mimic
     * couples to a joint that is not a revolute joint without limits.
     */
    private static Set<String> heldLimited(Robot robot) {
        Map<String, Boolean> free = new HashMap<>();
        Set<String> held = new HashSet<>();
        for (int i = 0; i < robot.chainSize(); i++) {
            JointInfo j = robot.chainJointInfo().get(i);
            free.put(
                    j.name(),
                    robot.chainJointType(i) == JointType.REVOLUTE
                            && Double.isInfinite(j.lower())
                            && Double.isInfinite(j.upper()));
            if (robot.chainJointType(i) == JointType.PRISMATIC) {
                held.add(j.name());
            }
        }
        for (OffChainJoint j : robot.offChain()) {
            free.put(
                    j.name(),
                    j.type() == JointType.REVOLUTE && Double.isInfinite(j.lower()) && Double.isInfinite(j.upper()));
            if (j.type() == JointType.PRISMATIC) {
                held.add(j.name());
            }
        }
        Map<String, List<String>> couplings = new HashMap<>();
        for (JointInfo j : robot.chainJointInfo()) {
            if (j.mimic() != null) {
                String leader = leaderName(robot, j.mimic());
                couplings
                        .computeIfAbsent(leader, name -> new ArrayList<>(List.of(name)))
                        .add(j.name());
            }
        }
        for (List<String> coupled : couplings.values()) {
            if (!coupled.stream().allMatch(free::get)) {
                coupled.stream().filter(free::get).forEach(held::add);
            }
        }
        return held;
    }

    private static String leaderName(Robot robot, Mimic m) {
        return m.leaderOffChain()
                ? robot.offChain().get(m.leader()).name()
                : robot.chainJointInfo().get(m.leader()).name();
    }

    /**
     * A chain joint as a URDF reads it back: its name, limits (±1e9 for a missing one of a
     * joint in {@code held}) and its leader by name.
     */
    private static String describe(Robot robot, JointInfo j, Set<String> held) {
        boolean slide = held.contains(j.name());
        double lower = slide ? urdfLimit(j.lower()) : j.lower(), upper = slide ? urdfLimit(j.upper()) : j.upper();
        Mimic m = j.mimic();
        String leader = m == null ? "" : leaderName(robot, m);
        return j.name() + " [" + lower + ", " + upper + "]"
                + (m == null ? "" : " follows " + leader + " x " + m.multiplier() + " + " + m.offset());
    }

    /** A limit as a URDF holds it for a joint that must have one: ±1e9 for none. */
    private static double urdfLimit(double x) {
        return Double.isInfinite(x) ? Math.copySign(1e9, x) : x;
    }

    @Test
    void anyNameRoundTrips() {
        String[] names = {
            "q\"uote",
            "<tag>",
            "a&b",
            "it's",
            "&amp;",
            "tab\there",
            "two\nlines",
            "cr\rlf",
            "\u00e9\u4e2d\ud83d\ude00",
            "\"/><joint name=\"x"
        };
        List<JointInfo> info = new ArrayList<>();
        List<DHJoint> rows = new ArrayList<>();
        for (int i = 0; i < names.length; i++) {
            info.add(i == 1 ? new JointInfo(names[i], -1, 1, new Mimic(0, 0.5, 0)) : JointInfo.unlimited(names[i]));
            rows.add(DHJoint.revolute(0.1 * (i + 1), 0.2, 0.05, 0.1));
        }
        Robot robot = Robot.fromDh(rows, DHConvention.STANDARD, null, null)
                .withJointInfo(info)
                .withName("a \"robot\" & <'arm'>\n");
        assertRoundTrips(robot);
        String urdf = ModelLoader.toUrdf(robot);
        assertTrue(urdf.contains("<joint name=\"it&apos;s\""), urdf);
        assertTrue(urdf.contains("<robot name=\"a &quot;robot&quot; &amp; &lt;&apos;arm&apos;&gt;&#10;\">"), urdf);
        assertTrue(urdf.contains("<mimic joint=\"q&quot;uote\""), urdf);
    }

    @Test
    void limitsAsUrdfdomAndPinocchioRequire() {
        Robot robot = Robot.fromDh(
                        List.of(
                                DHJoint.revolute(0.3, 0.2, 0.1, 0),
                                DHJoint.revolute(0.2, 0, 0, 0),
                                DHJoint.prismatic(0.1, 0.3, 0.2, 0),
                                DHJoint.prismatic(0, 0, 0.1, 0),
                                DHJoint.prismatic(0, 0.4, 0, 0)),
                        DHConvention.STANDARD,
                        null,
                        null)
                .withJointInfo(List.of(
                        new JointInfo("r", -1.5, 2.5, null),
                        JointInfo.unlimited("c"),
                        new JointInfo("p", -0.25, 0.5, null),
                        JointInfo.unlimited("free"),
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
        assertEquals(new JointInfo("half", 0, 1e9, null), back.chainJointInfo().get(4));
        assertEquals(
                new JointInfo("free", -1e9, 1e9, null), back.chainJointInfo().get(3));
        assertEquals(JointInfo.unlimited("c"), back.chainJointInfo().get(1));
    }

    @TestFactory
    Stream<DynamicTest> builtInModels() {
        return ModelLoader.models().stream()
                .map(name -> DynamicTest.dynamicTest(name, () -> assertRoundTrips(ModelLoader.load(name))));
    }

    @Test
    void urdfCopies() {
        assertRoundTrips(ModelLoader.load(URDFS.resolve("ur5.urdf"), "base_link", "tool0"));
        assertRoundTrips(ModelLoader.load(URDFS.resolve("panda.urdf"), null, "panda_leftfinger"));
        assertRoundTrips(ModelLoader.load(URDFS.resolve("panda.urdf"), null, "panda_rightfinger"));
        assertRoundTrips(ModelLoader.load(
                URDFS.resolve("tiago_pro.urdf"), "base_footprint", "gripper_left_fingertip_left_link"));
    }

    @Test
    void limitsMimicsBaseAndTool() {
        double[] base = SE3.exp(new double[] {0.3, -0.2, 1.1, 0.5, 0.1, -0.4}, new double[16]);
        double[] tool = SE3.exp(new double[] {0, 0.4, 0, 0, 0, 0.12}, new double[16]);
        Robot robot = Robot.fromDh(
                        List.of(
                                DHJoint.revolute(0.3, Math.PI / 2, 0.2, 0.1),
                                DHJoint.prismatic(0, 0, 0.1, 0.4),
                                DHJoint.revolute(0.2, -Math.PI / 2, 0, 0),
                                DHJoint.revolute(0.1, 0, 0, 0)),
                        DHConvention.MODIFIED,
                        base,
                        tool)
                .withJointInfo(List.of(
                        new JointInfo("shoulder", -1.5, 2.5, null),
                        new JointInfo("slide", 0, 0.3, null),
                        JointInfo.unlimited("elbow"),
                        new JointInfo("follower", -1, 1, new Mimic(2, -0.75, 0.3))))
                .withName("arm & \"hand\" <1>");
        assertRoundTrips(robot);
        String urdf = ModelLoader.toUrdf(robot);
        assertTrue(urdf.contains("<mimic joint=\"elbow\" multiplier=\"-0.75\" offset=\"0.3\"/>"), urdf);
        // elbow, without limits, leads a limited joint: written as revolute, not continuous,
        // whose configuration Pinocchio could not couple to the follower's.
        assertTrue(urdf.contains("<joint name=\"elbow\" type=\"revolute\">"), urdf);
        assertTrue(urdf.contains("<limit lower=\"-1e9\" upper=\"1e9\" effort=\"1e9\" velocity=\"1e9\"/>"), urdf);
    }

    @Test
    void offChainLeadersRoundTrip() throws Exception {
        String slide = "q\"uote' <&>", turn = "a&b<c>";
        double[] base = SE3.exp(new double[] {0.2, 0.1, -0.3, 0.1, 0, 0.3}, new double[16]);
        Robot robot = Robot.fromDh(
                        List.of(
                                DHJoint.revolute(0.3, Math.PI / 2, 0.2, 0.1),
                                DHJoint.revolute(0.2, 0, 0.1, 0),
                                DHJoint.prismatic(0.1, -Math.PI / 2, 0.05, 0.3),
                                DHJoint.revolute(0.1, 0.4, 0, 0)),
                        DHConvention.MODIFIED,
                        base,
                        null)
                .withJointInfo(
                        List.of(
                                new JointInfo("shoulder", -2, 2, null),
                                new JointInfo("coupled", -1, 1, Mimic.offChain(1, 0.5, 0.1)),
                                new JointInfo("finger", 0, 0.05, Mimic.offChain(0, -1, 0.01)),
                                new JointInfo("wrist", -3, 3, new Mimic(0, 2, 0))),
                        List.of(
                                new OffChainJoint(slide, JointType.PRISMATIC, 0, 0.04),
                                OffChainJoint.unlimited(turn, JointType.REVOLUTE)))
                .withName("off & \"chain\"");
        assertEquals(List.of("shoulder", turn, slide), robot.variableNames(), "each leader at its first follower");
        assertRoundTrips(robot);
        String urdf = ModelLoader.toUrdf(robot);
        assertTrue(
                urdf.contains("  <link name=\"off_chain1\"/>\n  <joint name=\"q&quot;uote&apos; &lt;&amp;&gt;\" "
                        + "type=\"prismatic\">\n    <parent link=\"base_link\"/>\n    <child link=\"off_chain1\"/>\n"
                        + "    <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 0 1\"/>\n"
                        + "    <limit lower=\"0\" upper=\"0.04\" effort=\"1e9\" velocity=\"1e9\"/>\n  </joint>\n"),
                urdf);
        assertTrue(
                urdf.contains("<joint name=\"a&amp;b&lt;c&gt;\" type=\"revolute\">\n    <parent link=\"base_link\"/>\n"
                        + "    <child link=\"off_chain2\"/>\n    <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 0 1\"/>\n"
                        + "    <limit lower=\"-1e9\" upper=\"1e9\" effort=\"1e9\" velocity=\"1e9\"/>"),
                urdf);
        assertTrue(urdf.contains("<mimic joint=\"a&amp;b&lt;c&gt;\" multiplier=\"0.5\" offset=\"0.1\"/>"), urdf);
        assertTrue(
                urdf.contains("<joint name=\"q&quot;uote&apos; &lt;&amp;&gt;_chain\" type=\"fixed\">\n"
                        + "    <parent link=\"base_link\"/>\n    <child link=\"chain_base\"/>\n  </joint>\n"),
                "named after the greatest leader: " + urdf);
        assertTrue(urdf.contains("<parent link=\"chain_base\"/>\n    <child link=\"link1\"/>"), urdf);
        assertFalse(
                ModelLoader.toUrdf(Robot.fromDh(
                                List.of(DHJoint.revolute(0.3, 0, 0, 0)), DHConvention.STANDARD, null, null))
                        .contains("chain_base"),
                "only with off-chain leaders");
        assertTrue(
                urdf.contains("<mimic joint=\"q&quot;uote&apos; &lt;&amp;&gt;\" multiplier=\"-1\" offset=\"0.01\"/>"),
                urdf);
        Robot back = ModelLoader.loadUrdf(urdf, "base_link", "tool0", "export.urdf");
        assertEquals(
                List.of(
                        new OffChainJoint(turn, JointType.REVOLUTE, -1e9, 1e9),
                        new OffChainJoint(slide, JointType.PRISMATIC, 0, 0.04)),
                back.offChain(),
                "in the order of first followers");
        JsonNode offChain = new ObjectMapper()
                .readTree(ModelLoader.toJson(robot))
                .get("poe")
                .get("off_chain");
        assertEquals(
                new ObjectMapper()
                        .readTree("[{\"name\": \"q\\\"uote' <&>\", \"type\": \"prismatic\", "
                                + "\"limits\": [0.0, 0.04]}, {\"name\": \"a&b<c>\", \"type\": \"revolute\"}]"),
                offChain);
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
        assertFalse(model.get("poe").has("off_chain"), "off_chain only for a robot with off-chain leaders");
        assertTrue(model.has("base") && model.has("tool") && !model.has("dh"));
    }

    @Test
    void screwJointsHaveNoUrdf() {
        Robot helical = Robot.fromPoe(
                new double[][] {{0, 0, 1, 0, 0, 0.05}, {1, 0, 0, 0, 0, 0}},
                SE3.identity(new double[16]),
                PoeForm.SPACE,
                null,
                null);
        KinematicsProperties.assertSameKinematics(
                helical,
                ModelLoader.loadJson(ModelLoader.toJson(helical), "export.json"),
                new double[] {0.3, 0.2},
                TOL);
        DiffkinException e = assertThrows(DiffkinException.class, () -> ModelLoader.toUrdf(helical));
        assertEquals("unsupported_joint", e.code());
        assertTrue(e.getMessage().contains("joint \"joint1\"") && e.getMessage().contains("0.05"), e.getMessage());
    }

    @Test
    void aModelFileHoldsTwoLimitsOrNone() {
        Robot robot = ModelLoader.load("planar2r")
                .withJointInfo(
                        List.of(new JointInfo("a", -1, Double.POSITIVE_INFINITY, null), JointInfo.unlimited("b")));
        DiffkinException e = assertThrows(DiffkinException.class, () -> ModelLoader.toJson(robot));
        assertEquals("bad_limits", e.code());
        assertTrue(e.getMessage().contains("joint \"a\""), e.getMessage());
    }
}
