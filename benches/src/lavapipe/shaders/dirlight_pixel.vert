layout(location = 2) out vec4 diffuse;
layout(location = 3) out vec4 ambient;
layout(location = 4) out vec3 normal;
layout(location = 5) out vec3 lightDir;
layout(location = 6) out vec3 halfVector;

void tutorial_main()
{
	normal = normalize(gl.NormalMatrix * Normal);
	lightDir = normalize(vec3(gl.LightSource0.position));
	halfVector = normalize(gl.LightSource0.halfVector.xyz);

	diffuse = gl.FrontMaterial.diffuse * gl.LightSource0.diffuse;
	ambient = gl.FrontMaterial.ambient * gl.LightSource0.ambient;
	ambient += gl.LightModel.ambient * gl.FrontMaterial.ambient;

	gl_Position = ftransform_gl();
}
