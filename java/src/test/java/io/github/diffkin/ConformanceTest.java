package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import com.fasterxml.jackson.databind.JsonNode;
import com.fasterxml.jackson.databind.ObjectMapper;
import com.fasterxml.jackson.databind.node.ObjectNode;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.List;
import java.util.stream.Stream;
import org.junit.jupiter.api.DynamicTest;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.TestFactory;

/** The request and response of spec/CONVENTIONS.md, section 11, frames on links included. */
class ConformanceTest {
    @Test
    void answersEveryConfiguration() throws Exception {
        String model = Files.readString(Fixtures.repo().resolve("models/planar2r.json"));
        JsonNode response = Conformance.respond("{\"model\": " + model + ", \"q\": [[0.5, -0.3], [0, 0], [1, 2]]}");
        JsonNode results = response.get("results");
        assertEquals(3, results.size());
        Robot robot = ModelLoader.loadJson(model, "planar2r.json");
        double[] q = {0.5, -0.3};
        Fixtures.assertClose(
                robot.fk(q, robot.newWorkspace(), new double[16]),
                Fixtures.rowMajor(results.get(0).get("T")),
                4,
                0,
                "T");
        Fixtures.assertClose(
                robot.jacobian(q, Frame.HYBRID, robot.newWorkspace(), new double[12]),
                Fixtures.rowMajor(results.get(0).get("J_hybrid")),
                2,
                0,
                "J_hybrid");
        assertEquals(6, results.get(2).get("J_body").size());
        assertEquals(2, results.get(2).get("J_space").get(0).size());
    }

    @Test
    void rejectsAnInvalidQ() {
        String request = "{\"model\": {\"poe\": {\"form\": \"space\", \"screws\": [[0,0,1,0,0,0]], "
                + "\"M\": [[1,0,0,1],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}}, \"q\": [[0.1], [0.1, 0.2]]}";
        DiffkinException e = assertThrows(DiffkinException.class, () -> Conformance.respond(request));
        assertEquals("q_shape", e.code());
        assertEquals("request: q[1]: expected 1 joint values, got 2 values", e.getMessage());
    }

    /**
     * Every raw request of spec/vectors/requests (spec/CONVENTIONS.md, section 11): refused
     * with its code, or, with {@code expected_error} null, answered as its {@code same_as}
     * request is.
     */
    @TestFactory
    Stream<DynamicTest> oddRequests() throws Exception {
        Path dir = Fixtures.repo().resolve("spec/vectors/requests");
        List<DynamicTest> tests = new ArrayList<>();
        ObjectMapper json = new ObjectMapper();
        try (Stream<Path> files = Files.list(dir)) {
            for (Path file :
                    files.filter(p -> p.toString().endsWith(".json")).sorted().toList()) {
                JsonNode root = json.readTree(file.toFile());
                assertEquals("diffkin-requests/1", root.get("schema").textValue(), file + ": schema");
                assertEquals(
                        root.get("number_of_cases").intValue(),
                        root.get("cases").size(),
                        file + ": number_of_cases");
                for (JsonNode c : root.get("cases")) {
                    String id = file.getFileName() + ":" + c.get("id").textValue();
                    byte[] request = c.get("request").textValue().getBytes(StandardCharsets.UTF_8);
                    tests.add(DynamicTest.dynamicTest(id, () -> {
                        if (c.get("expected_error").isNull()) {
                            assertEquals(
                                    Conformance.respond(c.get("same_as").textValue()),
                                    Conformance.respond(request),
                                    id);
                        } else {
                            String code = c.get("expected_error").textValue();
                            DiffkinException e = assertThrows(
                                    DiffkinException.class,
                                    () -> Conformance.respond(request),
                                    id + ": expected " + code);
                            assertEquals(code, e.code(), id + ": " + e.getMessage());
                            assertTrue(
                                    e.getMessage().startsWith("request: "),
                                    id + ": names the request: " + e.getMessage());
                        }
                    }));
                }
            }
        }
        assertFalse(tests.isEmpty(), "no requests in " + dir);
        return tests.stream();
    }

    @Test
    void bytesThatAreNotUtf8AreAJsonError() {
        String head = "{\"model\": {\"name\": \"";
        byte[] plain = (head + "arm\", \"poe\": {\"form\": \"space\", \"screws\": [[0,0,1,0,0,0]], "
                        + "\"M\": [[1,0,0,1],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}}, \"q\": [[0.5]]}")
                .getBytes(StandardCharsets.UTF_8);
        int at = head.length();
        // A lone byte 0xff, a lead byte without its continuation, an encoded surrogate, an overlong '/'.
        for (byte[] bad : List.of(
                new byte[] {(byte) 0xff},
                new byte[] {(byte) 0xc3},
                new byte[] {(byte) 0xed, (byte) 0xa0, (byte) 0x80},
                new byte[] {(byte) 0xc0, (byte) 0xaf})) {
            byte[] request = Arrays.copyOf(plain, plain.length + bad.length);
            System.arraycopy(plain, at, request, at + bad.length, plain.length - at);
            System.arraycopy(bad, 0, request, at, bad.length);
            DiffkinException e = assertThrows(DiffkinException.class, () -> Conformance.respond(request));
            assertEquals("json_syntax", e.code(), e.getMessage());
            assertTrue(e.getMessage().startsWith("request: not UTF-8 text: byte " + at + " is 0x"), e.getMessage());
            assertTrue(e.getMessage().chars().allMatch(ch -> ch >= 0x20 && ch < 0x7f), e.getMessage());
        }
        assertEquals(Conformance.respond(new String(plain, StandardCharsets.UTF_8)), Conformance.respond(plain));
    }

    @Test
    void jointValuesBeyond1e100AreOutOfRange() throws Exception {
        String model = Files.readString(Fixtures.repo().resolve("models/planar2r.json"));
        DiffkinException e = assertThrows(
                DiffkinException.class,
                () -> Conformance.respond("{\"model\": " + model + ", \"q\": [[0, 0], [0.5, -1.5e100]]}"));
        assertEquals("out_of_range", e.code());
        assertEquals("request: q[1][1]: expected a magnitude of at most 1e100, got -1.5E100", e.getMessage());
        assertEquals(
                2,
                Conformance.respond("{\"model\": " + model + ", \"q\": [[1e100, -1e100], [0, 0]]}")
                        .get("results")
                        .size());
        DiffkinException nested = assertThrows(
                DiffkinException.class,
                () -> Conformance.respond("{\"model\": {\"poe\": {\"form\": \"space\", \"screws\": [[0,0,1,0,0,0]], "
                        + "\"M\": [[1,0,0,1],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}}, \"q\": [[[0.1]]]}"));
        assertEquals("q_shape", nested.code(), nested.getMessage());
        assertTrue(nested.getMessage().startsWith("request: q[0][0]: "), nested.getMessage());
    }

    @Test
    void rejectsAnInvalidModel() {
        DiffkinException e = assertThrows(
                DiffkinException.class, () -> Conformance.respond("{\"model\": {\"name\": \"x\"}, \"q\": []}"));
        assertEquals("model_form", e.code());
        assertEquals(
                "unknown_field",
                assertThrows(DiffkinException.class, () -> Conformance.respond("{\"model\": {}, \"qs\": []}"))
                        .code());
    }

    @Test
    void answersUrdfModelsByAbsolutePath() throws Exception {
        Path ur5 = Fixtures.repo().resolve("spec/vectors/urdf/ur5.urdf");
        ObjectMapper json = new ObjectMapper();
        ObjectNode request = json.createObjectNode();
        request.putObject("model")
                .putObject("urdf")
                .put("path", ur5.toString())
                .put("base", "base_link")
                .put("tip", "tool0");
        request.putArray("q")
                .addArray()
                .add(0.1)
                .add(-0.5)
                .add(0.9)
                .add(0.2)
                .add(-0.3)
                .add(0.4);
        JsonNode result = Conformance.respond(json.writeValueAsString(request))
                .get("results")
                .get(0);
        Robot robot = ModelLoader.load(ur5, "base_link", "tool0");
        double[] q = {0.1, -0.5, 0.9, 0.2, -0.3, 0.4};
        Fixtures.assertClose(
                robot.jacobian(q, Frame.BODY, robot.newWorkspace(), new double[36]),
                Fixtures.rowMajor(result.get("J_body")),
                6,
                0,
                "J_body");
    }

    @Test
    void answersFramesOnLinks() throws Exception {
        String model = Files.readString(Fixtures.repo().resolve("models/planar2r.json"));
        String X = "[[0, -1, 0, 0.5], [1, 0, 0, 0], [0, 0, 1, 0.25], [0, 0, 0, 1]]";
        JsonNode response = Conformance.respond("{\"model\": " + model + ", \"q\": [[0.5, -0.3], [1, 2]], \"frames\": "
                + "[{\"link\": \"link1\"}, {\"link\": 2, \"point\": [0.1, 0.2, 0]}, {\"link\": \"base\", \"X\": " + X
                + "}]}");
        assertEquals(2, response.get("results").size());
        JsonNode frames = response.get("results").get(0).get("frames");
        assertEquals(3, frames.size());
        double q1 = 0.5, q2 = -0.3, c1 = Math.cos(q1), s1 = Math.sin(q1);
        double c12 = Math.cos(q1 + q2), s12 = Math.sin(q1 + q2);
        double x1 = c1,
                y1 = s1,
                px = x1 + 0.8 * c12 + 0.1 * c12 - 0.2 * s12,
                py = y1 + 0.8 * s12 + 0.1 * s12 + 0.2 * c12;
        // Rows w_x, w_y, w_z, v_x, v_y, v_z: link 1's frame, then the point on link 2, by hand.
        Fixtures.assertClose(
                new double[] {0, 0, 0, 0, 1, 0, -y1, 0, x1, 0, 0, 0},
                Fixtures.rowMajor(frames.get(0).get("J_hybrid")),
                2,
                1e-12,
                "link1 J_hybrid");
        Fixtures.assertClose(
                new double[] {0, 0, 0, 0, 1, 1, -py, -(py - y1), px, px - x1, 0, 0},
                Fixtures.rowMajor(frames.get(1).get("J_hybrid")),
                2,
                1e-12,
                "point on link 2 J_hybrid");
        Fixtures.assertClose(
                new double[] {0, 0, 0, 0, 1, 1, 0, y1, 0, -x1, 0, 0},
                Fixtures.rowMajor(frames.get(1).get("J_space")),
                2,
                1e-12,
                "point on link 2 J_space");
        Fixtures.assertClose(
                new double[] {px, py, 0},
                Arrays.stream(new int[] {3, 7, 11})
                        .mapToDouble(i -> Fixtures.rowMajor(frames.get(1).get("T"))[i])
                        .toArray(),
                1,
                1e-12,
                "the point");
        Fixtures.assertClose(new double[12], Fixtures.rowMajor(frames.get(2).get("J_body")), 2, 0, "the base's J");
        Fixtures.assertClose(
                Fixtures.rowMajor(new ObjectMapper().readTree(X)),
                Fixtures.rowMajor(frames.get(2).get("T")),
                4,
                0,
                "the base's T");
        assertFalse(
                Conformance.respond("{\"model\": " + model + ", \"q\": [[0, 0]]}")
                        .get("results")
                        .get(0)
                        .has("frames"),
                "no frames asked, none answered");
        assertEquals(
                0,
                Conformance.respond("{\"model\": " + model + ", \"q\": [[0, 0]], \"frames\": []}")
                        .get("results")
                        .get(0)
                        .get("frames")
                        .size());
    }

    @Test
    void answersNamedFramesOfAUrdf() throws Exception {
        Path panda = Fixtures.repo().resolve("spec/vectors/urdf/panda.urdf");
        ObjectMapper json = new ObjectMapper();
        ObjectNode request = json.createObjectNode();
        request.putObject("model")
                .putObject("urdf")
                .put("path", panda.toString())
                .put("base", "panda_link0")
                .put("tip", "panda_link8");
        double[] q = {0.1, -0.7, 0.4, -2.0, 0.3, 1.6, -0.5};
        Arrays.stream(q).forEach(request.putArray("q").addArray()::add);
        request.putArray("frames")
                .add(json.createObjectNode().put("link", "panda_hand"))
                .add(json.createObjectNode().put("link", "panda_hand").set("point", json.readTree("[0, 0, 0.1]")))
                .add(json.createObjectNode().put("link", 4));
        JsonNode frames = Conformance.respond(json.writeValueAsString(request))
                .get("results")
                .get(0)
                .get("frames");
        Robot robot = ModelLoader.load(panda, "panda_link0", "panda_link8");
        List<FrameOnLink> expected =
                List.of(robot.frame("panda_hand"), robot.point("panda_hand", new double[] {0, 0, 0.1}), robot.frame(4));
        String[] names = {"J_space", "J_body", "J_hybrid"};
        Frame[] kinds = {Frame.SPACE, Frame.BODY, Frame.HYBRID};
        for (int k = 0; k < 3; k++) {
            double[][] J = FramesTest.evaluate(robot, q, kinds[k], Order.WV, expected);
            for (int f = 0; f < 3; f++) {
                Fixtures.assertClose(
                        Arrays.copyOfRange(J[0], 42 * f, 42 * f + 42),
                        Fixtures.rowMajor(frames.get(f).get(names[k])),
                        7,
                        0,
                        "frame " + f + " " + names[k]);
                Fixtures.assertClose(
                        Arrays.copyOfRange(J[1], 16 * f, 16 * f + 16),
                        Fixtures.rowMajor(frames.get(f).get("T")),
                        4,
                        0,
                        "frame " + f + " T");
            }
        }
    }

    @Test
    void refusesBadFrameSpecs() throws Exception {
        String model = Files.readString(Fixtures.repo().resolve("models/planar2r.json"));
        String I = "[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]";
        String[][] cases = {
            {"unknown_field", "[{\"link\": 1, \"pt\": [0, 0, 0]}]", "request: frames[0]: unknown field \"pt\""},
            {"missing_field", "[{\"point\": [0, 0, 0]}]", "request: frames[0]: expected a field \"link\""},
            {"wrong_type", "{\"link\": 1}", "request: frames: expected an array, got an object"},
            {"wrong_type", "[\"link1\"]", "request: frames[0]: expected an object, got a string"},
            {
                "wrong_type",
                "[{\"link\": true}]",
                "request: frames[0].link: expected a link name or an integer link index, got a boolean"
            },
            {
                "wrong_type",
                "[{\"link\": 1.5}]",
                "request: frames[0].link: expected a link name or an integer link index, got a number 1.5"
            },
            {"wrong_type", "[{\"link\": 1, \"point\": \"up\"}]", "request: frames[0].point: expected an array"},
            {"wrong_type", "[{\"link\": 1, \"point\": [0, \"a\", 0]}]", "request: frames[0].point[1]: expected a number"
            },
            {
                "wrong_type",
                "[{\"link\": 1, \"point\": [0, 0, 0], \"X\": " + I + "}]",
                "request: frames[0]: expected at most one of"
            },
            {"not_in_chain", "[{\"link\": 1}, {\"link\": \"link9\"}]", "request: frames[1].link: frame \"link9\""},
            {"out_of_range", "[{\"link\": 3}]", "request: frames[0].link: expected a link index in 0..2, got 3"},
            {"out_of_range", "[{\"link\": -1}]", "got -1"},
            {"out_of_range", "[{\"link\": 100000000000000000000}]", "got 100000000000000000000"},
            {"wrong_shape", "[{\"link\": 1, \"point\": [0, 0]}]", "request: frames[0].point: expected 3 numbers, got 2"
            },
            {
                "wrong_shape",
                "[{\"link\": 1, \"X\": [[1, 0, 0, 0]]}]",
                "request: frames[0].X: expected a 4x4 matrix (4 rows), got 1 rows"
            },
            {
                "non_finite",
                "[{\"link\": 1, \"point\": [0, 1e999, 0]}]",
                "request: frames[0].point[1]: expected a finite number"
            },
            {
                "not_rigid",
                "[{\"link\": \"link2\", \"X\": [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}]",
                "request: frames[0].X: expected a rigid transform"
            },
        };
        for (String[] c : cases) {
            DiffkinException e = assertThrows(
                    DiffkinException.class,
                    () -> Conformance.respond("{\"model\": " + model + ", \"q\": [[0, 0]], \"frames\": " + c[1] + "}"),
                    c[1]);
            assertEquals(c[0], e.code(), c[1] + ": " + e.getMessage());
            assertTrue(e.getMessage().contains(c[2]), c[1] + ": the message names " + c[2] + ", got " + e.getMessage());
        }
    }
}
