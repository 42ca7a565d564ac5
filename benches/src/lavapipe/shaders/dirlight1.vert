layout(location = 0) out vec4 FrontColor;

void tutorial_main()
{
	vec3 normal, lightDir;
	vec4 diffuse, ambient, globalAmbient;
	float NdotL;

	normal = normalize(gl.NormalMatrix * Normal);
	lightDir = normalize(vec3(gl.LightSource0.position));
	NdotL = max(dot(normal, lightDir), 0.0);

	diffuse = gl.FrontMaterial.diffuse * gl.LightSource0.diffuse;
	ambient = gl.FrontMaterial.ambient * gl.LightSource0.ambient;
	globalAmbient = gl.LightModel.ambient * gl.FrontMaterial.ambient;

	FrontColor = clamp_vertex_color(NdotL * diffuse + globalAmbient + ambient);

	gl_Position = ftransform_gl();
}
