package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;

import com.fasterxml.jackson.databind.JsonNode;
import com.fasterxml.jackson.databind.ObjectMapper;
import com.fasterxml.jackson.databind.node.ObjectNode;
import java.nio.file.Files;
import java.nio.file.Path;
import org.junit.jupiter.api.Test;

/** The request and response of spec/CONVENTIONS.md, section 11. */
class ConformanceTest {
    @Test
    void answersEveryConfiguration() throws Exception {
        String model = Files.readString(Fixtures.repo().resolve("models/planar2r.json"));
        JsonNode response = Conformance.respond("{\"model\": " + model + ", \"q\": [[0.5, -0.3], [0, 0], [1, 2]]}");
        JsonNode results = response.get("results");
        assertEquals(3, results.size());
        Robot robot = ModelLoader.loadJson(model, "planar2r.json");
        double[] q = {0.5, -0.3};
        Fixtures.assertClose(robot.fk(q, robot.newWorkspace(), new double[16]),
                Fixtures.rowMajor(results.get(0).get("T")), 4, 0, "T");
        Fixtures.assertClose(robot.jacobian(q, Frame.HYBRID, robot.newWorkspace(), new double[12]),
                Fixtures.rowMajor(results.get(0).get("J_hybrid")), 2, 0, "J_hybrid");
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

    @Test
    void rejectsAnInvalidModel() {
        DiffkinException e = assertThrows(DiffkinException.class,
                () -> Conformance.respond("{\"model\": {\"name\": \"x\"}, \"q\": []}"));
        assertEquals("model_form", e.code());
        assertEquals("unknown_field", assertThrows(DiffkinException.class,
                () -> Conformance.respond("{\"model\": {}, \"qs\": []}")).code());
    }

    @Test
    void answersUrdfModelsByAbsolutePath() throws Exception {
        Path ur5 = Fixtures.repo().resolve("spec/vectors/urdf/ur5.urdf");
        ObjectMapper json = new ObjectMapper();
        ObjectNode request = json.createObjectNode();
        request.putObject("model").putObject("urdf").put("path", ur5.toString()).put("base", "base_link").put("tip", "tool0");
        request.putArray("q").addArray().add(0.1).add(-0.5).add(0.9).add(0.2).add(-0.3).add(0.4);
        JsonNode result = Conformance.respond(json.writeValueAsString(request)).get("results").get(0);
        Robot robot = ModelLoader.load(ur5, "base_link", "tool0");
        double[] q = {0.1, -0.5, 0.9, 0.2, -0.3, 0.4};
        Fixtures.assertClose(robot.jacobian(q, Frame.BODY, robot.newWorkspace(), new double[36]),
                Fixtures.rowMajor(result.get("J_body")), 6, 0, "J_body");
    }
}
