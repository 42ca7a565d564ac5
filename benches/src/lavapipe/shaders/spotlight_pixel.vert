layout(location = 2) out vec4 diffuse;
layout(location = 3) out vec4 ambientGlobal;
layout(location = 4) out vec4 ambient;
layout(location = 5) out vec3 normal;
layout(location = 6) out vec3 lightDir;
layout(location = 7) out vec3 halfVector;
layout(location = 8) out float dist;

void tutorial_main()
{
	vec4 ecPos;
	vec3 aux;

	normal = normalize(gl.NormalMatrix * Normal);

	ecPos = gl.ModelViewMatrix * Vertex;
	aux = vec3(gl.LightSource0.position-ecPos);
	lightDir = normalize(aux);
	dist = length(aux);

	halfVector = normalize(gl.LightSource0.halfVector.xyz);

	diffuse = gl.FrontMaterial.diffuse * gl.LightSource0.diffuse;
	ambient = gl.FrontMaterial.ambient * gl.LightSource0.ambient;
	ambientGlobal = gl.LightModel.ambient * gl.FrontMaterial.ambient;

	gl_Position = ftransform_gl();
}
