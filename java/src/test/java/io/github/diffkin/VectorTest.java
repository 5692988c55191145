package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assumptions.assumeTrue;

import com.fasterxml.jackson.databind.JsonNode;
import com.fasterxml.jackson.databind.ObjectMapper;
import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.List;
import java.util.stream.Stream;
import org.junit.jupiter.api.DynamicContainer;
import org.junit.jupiter.api.DynamicNode;
import org.junit.jupiter.api.DynamicTest;
import org.junit.jupiter.api.TestFactory;

/**
 * The peer-generated vectors of spec/vectors (CONVENTIONS.md, section 10): every case's T,
 * J_space, J_body and J_hybrid to the file's tolerance.abs, and order vw as the row swap;
 * and the invalid inputs of spec/vectors/invalid, when that directory exists.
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

    private static DynamicContainer vectorFile(Path file) throws IOException {
        JsonNode root = JSON.readTree(file.toFile());
        assertEquals("diffkin-vectors/1", root.path("schema").asText(), file + ": schema");
        double tol = root.get("tolerance").get("abs").doubleValue();
        List<DynamicNode> cases = new ArrayList<>();
        int count = 0;
        JsonNode groups = root.get("groups");
        for (int g = 0; g < groups.size(); g++) {
            JsonNode group = groups.get(g);
            String source = file.getFileName() + " groups[" + g + "].model";
            Robot robot = ModelLoader.loadJson(group.get("model").toString(), source);
            for (JsonNode c : group.get("cases")) {
                count++;
                cases.add(DynamicTest.dynamicTest(c.get("id").asText(), () -> checkCase(robot, c, tol)));
            }
        }
        assertEquals(root.get("number_of_cases").intValue(), count, file + ": number_of_cases");
        return DynamicContainer.dynamicContainer(file.getFileName().toString(), cases);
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
        if (!Files.isDirectory(dir)) {
            return Stream.of(DynamicTest.dynamicTest("spec/vectors/invalid",
                    () -> assumeTrue(false, dir + " does not exist: no invalid-input vectors to run")));
        }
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
     * A case without q is an invalid model; with {@code q} (a list of joint vectors) or
     * {@code q_text} (that list as raw JSON) a valid model and invalid joint values, checked
     * through the conformance request and, for {@code q}, through the Robot API.
     */
    private static void checkInvalid(JsonNode c) {
        JsonNode input = c.get("input");
        String text = input.isTextual() ? input.textValue() : input.toString();
        String id = c.get("id").asText();
        String code = c.get("expected_error").asText();
        if (!c.has("q") && !c.has("q_text")) {
            assertCode(code, () -> ModelLoader.loadJson(text, id), id);
            return;
        }
        String qs = c.has("q_text") ? c.get("q_text").textValue() : c.get("q").toString();
        assertCode(code, () -> Conformance.respond("{\"model\": " + text + ", \"q\": " + qs + "}"), id + " request");
        if (c.has("q")) {
            Robot robot = ModelLoader.loadJson(text, id);
            for (JsonNode q : c.get("q")) {
                double[] values = new double[q.size()];
                for (int i = 0; i < values.length; i++) {
                    values[i] = q.get(i).doubleValue();
                }
                assertCode(code, () -> robot.fk(values, robot.newWorkspace(), new double[16]), id + " fk");
                for (Frame frame : Frame.values()) {
                    assertCode(code, () -> robot.jacobian(values, frame, robot.newWorkspace(),
                            new double[6 * robot.dof()]), id + " jacobian " + frame);
                }
            }
        }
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
            return paths.filter(p -> p.toString().endsWith(".json") && Files.isRegularFile(p)).sorted().toList();
        }
    }
}
