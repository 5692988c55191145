package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;

import com.fasterxml.jackson.databind.JsonNode;
import java.nio.file.Files;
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
}
