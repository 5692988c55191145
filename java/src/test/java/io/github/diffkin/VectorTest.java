package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTimeout;
import static org.junit.jupiter.api.Assertions.assertTrue;

import com.fasterxml.jackson.databind.JsonNode;
import com.fasterxml.jackson.databind.ObjectMapper;
import com.fasterxml.jackson.databind.node.ArrayNode;
import com.fasterxml.jackson.databind.node.ObjectNode;
import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.time.Duration;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.List;
import java.util.stream.Stream;
import org.junit.jupiter.api.DynamicContainer;
import org.junit.jupiter.api.DynamicNode;
import org.junit.jupiter.api.DynamicTest;
import org.junit.jupiter.api.TestFactory;

/**
 * The peer-generated vectors of spec/vectors (CONVENTIONS.md, section 10): every case's T,
 * J_space, J_body and J_hybrid to the file's tolerance.abs, and order vw as the row swap,
 * with URDF paths relative to spec/vectors; and every case of spec/vectors/invalid: models,
 * URDF texts, joint values, and generated inputs that must load and evaluate.
 */
class VectorTest {
    private static final ObjectMapper JSON = new ObjectMapper();
    private static final Path VECTORS = Fixtures.repo().resolve("spec/vectors");

    @TestFactory
    Stream<DynamicNode> vectorFiles() throws IOException {
        List<Path> files = jsonFiles(VECTORS);
        assertFalse(files.isEmpty(), "no vector files in " + VECTORS);
        List<DynamicNode> nodes = new ArrayList<>();
        for (Path file : files) {
            nodes.add(vectorFile(file));
        }
        return nodes.stream();
    }

    /** One container per group, each holding its cases: every group of the file is read. */
    private static DynamicContainer vectorFile(Path file) throws IOException {
        JsonNode root = JSON.readTree(file.toFile());
        assertEquals("diffkin-vectors/1", root.path("schema").asText(), file + ": schema");
        double tol = root.get("tolerance").get("abs").doubleValue();
        List<DynamicNode> containers = new ArrayList<>();
        int count = 0;
        JsonNode groups = root.get("groups");
        for (int g = 0; g < groups.size(); g++) {
            JsonNode group = groups.get(g);
            Robot robot = groupRobot(file, g, group);
            List<DynamicNode> cases = new ArrayList<>();
            for (JsonNode c : group.get("cases")) {
                count++;
                cases.add(DynamicTest.dynamicTest(c.get("id").asText(), () -> checkCase(robot, c, tol)));
            }
            assertFalse(cases.isEmpty(), file + " groups[" + g + "]: no cases");
            containers.add(DynamicContainer.dynamicContainer(
                    "groups[" + g + "] " + group.get("model").path("name").asText(), cases));
        }
        assertEquals(groups.size(), containers.size(), file + ": every group");
        assertEquals(root.get("number_of_cases").intValue(), count, file + ": number_of_cases");
        return DynamicContainer.dynamicContainer(file.getFileName().toString(), containers);
    }

    private static Robot groupRobot(Path file, int g, JsonNode group) {
        String source = file.getFileName() + " groups[" + g + "].model";
        return ModelLoader.loadJson(group.get("model").toString(), source, VECTORS);
    }

    /**
     * The groups of joints.json whose cases are flagged {@code off_chain} (the Panda's right
     * finger and Tiago Pro's fingertip) load with their off-chain leader as the last joint
     * variable, and the follower before a prismatic joint takes no entry of q.
     */
    @TestFactory
    Stream<DynamicTest> offChainGroupsOfJointsJson() throws IOException {
        Path file = VECTORS.resolve("joints.json");
        JsonNode groups = JSON.readTree(file.toFile()).get("groups");
        List<DynamicTest> tests = new ArrayList<>();
        for (int g = 0; g < groups.size(); g++) {
            JsonNode group = groups.get(g);
            boolean offChain = false;
            for (JsonNode c : group.get("cases")) {
                offChain |= c.get("flags").toString().contains("\"off_chain\"");
            }
            if (offChain) {
                Robot robot = groupRobot(file, g, group);
                tests.add(DynamicTest.dynamicTest(
                        group.get("model").path("name").asText(), () -> {
                            assertEquals(1, robot.offChain().size(), "one off-chain leader");
                            assertEquals(
                                    -1,
                                    robot.variableChainIndex(robot.dof() - 1),
                                    "the last variable is off the chain");
                            assertEquals(robot.offChain().get(0).name(), robot.variableName(robot.dof() - 1));
                            for (JsonNode c : group.get("cases")) {
                                assertEquals(
                                        robot.dof(),
                                        c.get("q").size(),
                                        c.get("id").asText() + ": q");
                            }
                        }));
            }
        }
        assertEquals(2, tests.size(), "the Panda's right finger and Tiago Pro's fingertip");
        return tests.stream();
    }

    private static void checkCase(Robot robot, JsonNode c, double tol) {
        String id = c.get("id").asText();
        int n = robot.dof();
        double[] q = Fixtures.rowMajor(JSON.createArrayNode().add(c.get("q")));
        Workspace ws = robot.newWorkspace();
        Fixtures.assertClose(Fixtures.rowMajor(c.get("T")), robot.fk(q, ws, new double[16]), 4, tol, id + " T");
        String[] names = {"J_space", "J_body", "J_hybrid"};
        Frame[] frames = {Frame.SPACE, Frame.BODY, Frame.HYBRID};
        for (int k = 0; k < frames.length; k++) {
            double[] expected = Fixtures.rowMajor(c.get(names[k]));
            double[] wv = robot.jacobian(q, frames[k], Order.WV, ws, new double[6 * n]);
            Fixtures.assertClose(expected, wv, n, tol, id + " " + names[k]);
            double[] vw = robot.jacobian(q, frames[k], Order.VW, ws, new double[6 * n]);
            Fixtures.assertClose(Fixtures.swapHalves(expected, n), vw, n, tol, id + " " + names[k] + " order vw");
        }
    }

    @TestFactory
    Stream<DynamicNode> invalidInputs() throws IOException {
        Path dir = VECTORS.resolve("invalid");
        List<Path> files = jsonFiles(dir);
        assertFalse(files.isEmpty(), "no invalid-input files in " + dir);
        List<DynamicNode> nodes = new ArrayList<>();
        for (Path file : files) {
            JsonNode root = JSON.readTree(file.toFile());
            List<JsonNode> invalid = invalidCases(root);
            if (root.has("number_of_cases")) {
                assertEquals(root.get("number_of_cases").intValue(), invalid.size(), file + ": number_of_cases");
            }
            List<DynamicNode> cases = new ArrayList<>();
            for (JsonNode c : invalid) {
                cases.add(DynamicTest.dynamicTest(c.get("id").asText(), () -> checkInvalid(c)));
            }
            nodes.add(DynamicContainer.dynamicContainer(file.getFileName().toString(), cases));
        }
        return nodes.stream();
    }

    /** A file holds one case object, a list of cases, or an object with a "cases" list. */
    private static List<JsonNode> invalidCases(JsonNode root) {
        List<JsonNode> cases = new ArrayList<>();
        JsonNode list = root.isArray() ? root : root.has("cases") ? root.get("cases") : null;
        if (list == null) {
            cases.add(root);
        } else {
            list.forEach(cases::add);
        }
        return cases;
    }

    /**
     * A case with {@code urdf} is URDF text read between {@code base} and {@code tip}; with
     * {@code generate} a model the test builds; otherwise {@code input} is a model, with
     * {@code q} (a list of joint vectors) or {@code q_text} (that list as raw JSON) invalid
     * joint values for it, checked through the conformance request and, for {@code q},
     * through the Robot API. An {@code expected_error} of null means it must load and
     * evaluate at q (default 0) with finite results; with {@code same_as} (a plain model) it
     * must also give that model's fk and three Jacobians to 1e-12 at q = 0 and at
     * q_i = 0.1 (i + 1) (spec/CONVENTIONS.md, section 8.1).
     */
    private static void checkInvalid(JsonNode c) {
        String id = c.get("id").asText();
        JsonNode expected = c.get("expected_error");
        if (expected.isNull() && c.has("same_as")) {
            assertSameRobot(ModelLoader.loadJson(c.get("same_as").toString(), id + " same_as"), robot(c), id);
        }
        if (expected.isNull()) {
            assertTimeout(
                    Duration.ofSeconds(30),
                    () -> evaluate(robot(c), c.has("q") ? c.get("q") : null, id),
                    id + ": bounded time");
            return;
        }
        String code = expected.asText();
        if (!c.has("input") || !c.has("q") && !c.has("q_text")) {
            assertCode(code, () -> robot(c), id);
            return;
        }
        String text = modelText(c.get("input"));
        String qs = c.has("q_text") ? c.get("q_text").textValue() : c.get("q").toString();
        assertCode(code, () -> Conformance.respond("{\"model\": " + text + ", \"q\": " + qs + "}"), id + " request");
        if (c.has("q")) {
            Robot robot = robot(c);
            for (JsonNode q : c.get("q")) {
                double[] values = vector(q);
                assertCode(code, () -> robot.fk(values, robot.newWorkspace(), new double[16]), id + " fk");
                for (Frame frame : Frame.values()) {
                    assertCode(
                            code,
                            () -> robot.jacobian(values, frame, robot.newWorkspace(), new double[6 * robot.dof()]),
                            id + " jacobian " + frame);
                }
            }
        }
    }

    /** fk and the three Jacobians of {@code actual} equal those of {@code expected} to 1e-12, at q = 0 and q_i = 0.1 (i + 1). */
    private static void assertSameRobot(Robot expected, Robot actual, String id) {
        int n = expected.dof();
        assertEquals(n, actual.dof(), id + ": dof");
        double[] ramp = new double[n];
        for (int i = 0; i < n; i++) {
            ramp[i] = 0.1 * (i + 1);
        }
        for (double[] q : List.of(new double[n], ramp)) {
            String at = id + " at q = " + Arrays.toString(q);
            Fixtures.assertClose(
                    expected.fk(q, expected.newWorkspace(), new double[16]),
                    actual.fk(q, actual.newWorkspace(), new double[16]),
                    4,
                    1e-12,
                    at + " T");
            for (Frame frame : Frame.values()) {
                Fixtures.assertClose(
                        expected.jacobian(q, frame, expected.newWorkspace(), new double[6 * n]),
                        actual.jacobian(q, frame, actual.newWorkspace(), new double[6 * n]),
                        n,
                        1e-12,
                        at + " J " + frame);
            }
        }
    }

    /** The robot of a case: its URDF text, its generated model or its input model. */
    private static Robot robot(JsonNode c) {
        String id = c.get("id").asText();
        if (c.has("urdf")) {
            return ModelLoader.loadUrdf(
                    c.get("urdf").textValue(),
                    c.path("base").textValue(),
                    c.path("tip").textValue(),
                    id + ".urdf");
        }
        if (c.has("generate")) {
            return ModelLoader.fromTree(generated(c.get("generate")), Where.root(id), null);
        }
        return ModelLoader.loadJson(modelText(c.get("input")), id);
    }

    private static String modelText(JsonNode input) {
        return input.isTextual() ? input.textValue() : input.toString();
    }

    /** A {@code dh_chain}: that many standard DH revolute rows with the given a and alpha. */
    private static JsonNode generated(JsonNode spec) {
        assertEquals("dh_chain", spec.get("kind").asText(), "generate.kind");
        ObjectNode dh = JSON.createObjectNode().putObject("dh").put("convention", "standard");
        ArrayNode rows = dh.putArray("joints");
        for (int i = 0; i < spec.get("joints").intValue(); i++) {
            rows.addObject()
                    .put("type", "revolute")
                    .put("a", spec.get("a").doubleValue())
                    .put("alpha", spec.get("alpha").doubleValue())
                    .put("d", 0.0)
                    .put("theta", 0.0);
        }
        return JSON.createObjectNode().set("dh", dh);
    }

    /** fk and the three Jacobians at each q (default: q = 0) are finite. */
    private static void evaluate(Robot robot, JsonNode qs, String id) {
        List<double[]> configurations = new ArrayList<>();
        if (qs == null) {
            configurations.add(new double[robot.dof()]);
        } else {
            qs.forEach(q -> configurations.add(vector(q)));
        }
        Workspace ws = robot.newWorkspace();
        double[] T = new double[16];
        double[] J = new double[6 * robot.dof()];
        for (double[] q : configurations) {
            assertTrue(Arrays.stream(robot.fk(q, ws, T)).allMatch(Double::isFinite), id + ": finite T");
            for (Frame frame : Frame.values()) {
                assertTrue(
                        Arrays.stream(robot.jacobian(q, frame, ws, J)).allMatch(Double::isFinite),
                        id + ": finite J " + frame);
            }
        }
    }

    private static double[] vector(JsonNode q) {
        double[] values = new double[q.size()];
        for (int i = 0; i < values.length; i++) {
            values[i] = q.get(i).doubleValue();
        }
        return values;
    }

    private static void assertCode(String code, org.junit.jupiter.api.function.Executable call, String what) {
        DiffkinException e = assertThrows(DiffkinException.class, call, what + ": expected " + code);
        assertEquals(code, e.code(), what + ": " + e.getMessage());
    }

    private static List<Path> jsonFiles(Path dir) throws IOException {
        if (!Files.isDirectory(dir)) {
            return List.of();
        }
        try (Stream<Path> paths = Files.list(dir)) {
            return paths.filter(p -> p.toString().endsWith(".json") && Files.isRegularFile(p))
                    .sorted()
                    .toList();
        }
    }
}
